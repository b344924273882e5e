// NIST StRD nonlinear regression: all 27 problems, both starts, through Fit() with its default
// options (single start, Wald statistics). Certified values are read from the files in
// TWISTFIT_SHARED_DIR/nist. Scores are log relative errors (LRE, capped at 11) as in Ceres's
// examples/nist.cc.
//   start 2 (near): every problem: parameters LRE >= 6, standard deviations LRE >= 4, status ok.
//   start 1 (far):  the same for every problem but BoxBOD, which must come out as
//                   not_converged (the solver stops at the constant-model asymptote, SSE 9771
//                   against the certified 1168), not as a result.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "nist_problems.h"
#include "shared_data.h"
#include "twistfit/fit/least_squares.h"

namespace twistfit::fit::nist {
namespace {

constexpr double kMinParamLre = 6;  // significant digits of the certified parameters
constexpr double kMinSdLre = 4;     // of the certified standard deviations
constexpr double kMinRssLre = 6;
// Trap 3: Lanczos1's certified RSS (1.4e-25) is below what 11-digit data reproduce: bound it.
constexpr double kLanczos1RssBound = 1e-19;

std::string Dir() { return std::string(TWISTFIT_SHARED_DIR) + "/nist"; }

struct Score {
  double param = 11, sd = 11, rss = 11;
  FitStatus status = FitStatus::kInvalidProblem;
  int iterations = 0;
  double cond = 0;
  int evaluations = 0;   // residual evaluations of the winning solve
  int householder = 0;   // of them, compressed by Householder QR (the rest by Cholesky)
};

// NIST certifies the classical standard deviations s sqrt((J^T J)^-1_jj), which assume
// independent errors. Several of these data sets are not in time order, and some residual
// sequences are autocorrelated, so the AR(1) correction is switched off; everything else is
// the default FitOptions.
FitOptions NistOptions() {
  FitOptions opt;
  opt.autocorrelation = AutocorrelationCorrection::kNone;
  return opt;
}

Score Solve(const NistProblem& np, int start, FitResult* out) {
  FitResult r = Fit(MakeProblem(np, start), NistOptions());
  Score s;
  s.status = r.status;
  s.iterations = r.solver.iterations;
  s.cond = r.identifiability.condition_number;
  s.evaluations = r.solver.residual_evaluations;
  s.householder = r.solver.householder_evaluations;
  std::vector<double> b(np.p), sd(np.p, 0);
  for (int j = 0; j < np.p; ++j) {
    b[j] = r.parameters[j].value;
    sd[j] = r.parameters[j].standard_error.value_or(0);
  }
  // Trap 4: Eckerle4's b1 and b2 are determined up to a common sign.
  if (np.name == "Eckerle4" && b[1] < 0) b[0] = -b[0], b[1] = -b[1];
  for (int j = 0; j < np.p; ++j) {
    s.param = std::min(s.param, Lre(b[j], np.certified[j]));
    s.sd = std::min(s.sd, Lre(sd[j], np.certified_sd[j]));
  }
  s.rss = Lre(r.sse, np.certified_rss);
  *out = std::move(r);
  return s;
}

class Nist : public ::testing::Test {
 protected:
  void SetUp() override {
    TWISTFIT_REQUIRE_SHARED(Dir(), "NIST StRD nonlinear regression files");
  }
};

TEST_F(Nist, AllProblemsBothStarts) {
  std::printf("%-9s %5s %-16s %7s %7s %7s %6s %9s %9s\n", "problem", "start", "status", "LRE(b)",
              "LRE(sd)", "LRE(rss)", "iter", "cond(JD)", "evals/QR");
  double worst_param[3] = {11, 11, 11}, worst_sd[3] = {11, 11, 11};
  std::string worst_param_name[3], worst_sd_name[3];
  int ok_count = 0, evaluations = 0, householder = 0;
  for (const std::string& name : ProblemNames()) {
    std::string err;
    const auto np = ReadProblem(Dir(), name, &err);
    ASSERT_TRUE(np.has_value()) << err;
    for (int start : {1, 2}) {
      FitResult r;
      const Score s = Solve(*np, start, &r);
      std::printf("%-9s %5d %-16s %7.2f %7.2f %7.2f %6d %9.2e %5d/%-4d\n", name.c_str(), start,
                  ToString(s.status), s.param, s.sd, s.rss, s.iterations, s.cond, s.evaluations,
                  s.householder);
      evaluations += s.evaluations;
      householder += s.householder;
      const bool expect_failure = name == "BoxBOD" && start == 1;
      if (expect_failure) {
        EXPECT_EQ(s.status, FitStatus::kNotConverged)
            << name << " start " << start << ": " << r.message;
        EXPECT_FALSE(r.usable());
        std::printf("          -> %s\n", r.message.c_str());
        continue;
      }
      ++ok_count;
      EXPECT_EQ(s.status, FitStatus::kOk) << name << " start " << start << ": " << r.message;
      EXPECT_GE(s.param, kMinParamLre) << name << " start " << start;
      EXPECT_GE(s.sd, kMinSdLre) << name << " start " << start;
      if (name == "Lanczos1")
        EXPECT_LE(r.sse, kLanczos1RssBound) << name << " start " << start;
      else
        EXPECT_GE(s.rss, kMinRssLre) << name << " start " << start;
      // Trap 1: dof is n - p whatever the file says.
      EXPECT_EQ(r.dof, np->n - np->p) << name;
      if (name != "Lanczos1") {
        EXPECT_GE(Lre(r.sigma, np->certified_rsd), kMinRssLre) << name;
      }
      for (int k : {start, 0}) {
        if (s.param < worst_param[k]) worst_param[k] = s.param, worst_param_name[k] = name;
        if (s.sd < worst_sd[k]) worst_sd[k] = s.sd, worst_sd_name[k] = name;
      }
    }
  }
  std::printf("worst LRE(b):  start 1 %.2f (%s), start 2 %.2f (%s)\n", worst_param[1],
              worst_param_name[1].c_str(), worst_param[2], worst_param_name[2].c_str());
  std::printf("worst LRE(sd): start 1 %.2f (%s), start 2 %.2f (%s)\n", worst_sd[1],
              worst_sd_name[1].c_str(), worst_sd[2], worst_sd_name[2].c_str());
  std::printf("good fits: %d of 54 solves (53 expected)\n", ok_count);
  EXPECT_EQ(ok_count, 53);
  // The cost function compresses the residuals by Cholesky when the Gram matrix is provably
  // well-conditioned, else by Householder QR (least_squares.h): both paths must have carried
  // part of these certified results.
  std::printf("evaluations: %d, of them by Householder QR: %d\n", evaluations, householder);
  EXPECT_GT(householder, 0);
  EXPECT_LT(householder, evaluations);
}

// Multi-start is an honest way out of BoxBOD's far start: the best of several seeded starts.
TEST_F(Nist, MultiStartRescuesBoxBodStart1) {
  std::string err;
  const auto np = ReadProblem(Dir(), "BoxBOD", &err);
  ASSERT_TRUE(np.has_value()) << err;
  FitOptions opt = NistOptions();
  opt.num_starts = 8;
  const FitResult r = Fit(MakeProblem(*np, 1), opt);
  EXPECT_EQ(r.status, FitStatus::kOk) << r.message;
  for (int j = 0; j < np->p; ++j)
    EXPECT_GE(Lre(r.parameters[j].value, np->certified[j]), kMinParamLre);
}

TEST(NistReader, ReportsMissingFileWithPath) {
  std::string err;
  EXPECT_FALSE(ReadProblem("/nonexistent", "Misra1a", &err).has_value());
  EXPECT_EQ(err, "/nonexistent/Misra1a.dat: cannot open");
}

}  // namespace
}  // namespace twistfit::fit::nist
