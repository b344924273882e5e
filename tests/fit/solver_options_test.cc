// The solver settings of FitOptions (trust region, linear solver, compressed residuals, numeric
// Jacobian) that the fit-method study (apps/studies/fit_methods.cc) compares. Protects:
//  * that each setting reaches Ceres (Ceres's own summary says what it ran, and how many rows it
//    was given: m + 1 compressed, n uncompressed), so a study row is not the default in disguise;
//  * that every offered setting still gets NIST's certified values (independent reference:
//    NIST StRD, 11 digits) on an easy and a hard problem from both starts — a setting that
//    changes the answer is a bug, not a speed trade;
//  * that the numeric Jacobian never asks the model for its Jacobian, and that its standard
//    errors agree with the certified ones (central differences: ~1e-10 relative).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "fit/nist_problems.h"
#include "shared_data.h"
#include "twistfit/fit/least_squares.h"

namespace twistfit::fit {
namespace {

using nist::Lre;

constexpr double kMinParamLre = 6;  // as the NIST suite (nist_test.cc)
constexpr double kMinSdLre = 4;

std::string Dir() { return std::string(TWISTFIT_SHARED_DIR) + "/nist"; }

struct Setting {
  const char* name;
  TrustRegion tr;
  LinearSolver ls;
  bool compress;
  JacobianMethod jac;
};
const Setting kSettings[] = {
    {"lm qr compressed", TrustRegion::kLevenbergMarquardt, LinearSolver::kDenseQr, true, JacobianMethod::kAnalytic},
    {"lm qr full", TrustRegion::kLevenbergMarquardt, LinearSolver::kDenseQr, false, JacobianMethod::kAnalytic},
    {"lm cholesky full", TrustRegion::kLevenbergMarquardt, LinearSolver::kDenseNormalCholesky, false, JacobianMethod::kAnalytic},
    {"lm cholesky compressed", TrustRegion::kLevenbergMarquardt, LinearSolver::kDenseNormalCholesky, true, JacobianMethod::kAnalytic},
    {"dogleg qr compressed", TrustRegion::kDogleg, LinearSolver::kDenseQr, true, JacobianMethod::kAnalytic},
    {"dogleg qr full", TrustRegion::kDogleg, LinearSolver::kDenseQr, false, JacobianMethod::kAnalytic},
    {"lm qr compressed numeric", TrustRegion::kLevenbergMarquardt, LinearSolver::kDenseQr, true, JacobianMethod::kNumeric},
};

FitOptions Options(const Setting& s) {
  FitOptions o;
  o.autocorrelation = AutocorrelationCorrection::kNone;  // NIST certifies i.i.d. sd (nist_test.cc)
  o.trust_region = s.tr;
  o.linear_solver = s.ls;
  o.compress_residuals = s.compress;
  o.jacobian = s.jac;
  return o;
}

class SolverOptions : public ::testing::Test {
 protected:
  void SetUp() override { TWISTFIT_REQUIRE_SHARED(Dir(), "NIST StRD nonlinear regression files"); }
  nist::NistProblem Read(const std::string& name) {
    std::string err;
    auto np = nist::ReadProblem(Dir(), name, &err);
    EXPECT_TRUE(np.has_value()) << err;
    return np.value_or(nist::NistProblem{});
  }
};

TEST_F(SolverOptions, EachSettingReachesCeres) {
  const nist::NistProblem np = Read("Misra1a");
  ASSERT_GT(np.n, 0);
  for (const Setting& s : kSettings) {
    const FitResult r = Fit(nist::MakeProblem(np, 1), Options(s));
    ASSERT_EQ(r.status, FitStatus::kOk) << s.name << ": " << r.message;
    EXPECT_EQ(r.solver.trust_region, s.tr == TrustRegion::kDogleg ? "DOGLEG" : "LEVENBERG_MARQUARDT") << s.name;
    EXPECT_EQ(r.solver.linear_solver,
              s.ls == LinearSolver::kDenseQr ? "DENSE_QR" : "DENSE_NORMAL_CHOLESKY") << s.name;
    EXPECT_EQ(r.solver.ceres_residuals, s.compress ? np.p + 1 : np.n) << s.name;
    EXPECT_EQ(r.solver.jacobian, s.jac == JacobianMethod::kNumeric ? "numeric" : "analytic") << s.name;
  }
}

// Misra1a (lower difficulty) and Thurber (higher: 7 parameters, rational model) from both starts.
TEST_F(SolverOptions, EverySettingGetsCertifiedValues) {
  for (const char* name : {"Misra1a", "Thurber"}) {
    const nist::NistProblem np = Read(name);
    ASSERT_GT(np.n, 0);
    for (int start : {1, 2})
      for (const Setting& s : kSettings) {
        const FitResult r = Fit(nist::MakeProblem(np, start), Options(s));
        ASSERT_EQ(r.status, FitStatus::kOk) << name << " start " << start << ", " << s.name << ": " << r.message;
        for (int j = 0; j < np.p; ++j) {
          EXPECT_GE(Lre(r.parameters[j].value, np.certified[j]), kMinParamLre)
              << name << " start " << start << ", " << s.name << ", b" << j + 1;
          EXPECT_GE(Lre(r.parameters[j].standard_error.value_or(0), np.certified_sd[j]), kMinSdLre)
              << name << " start " << start << ", " << s.name << ", sd b" << j + 1;
        }
      }
  }
}

// Why the default trust region stays Levenberg-Marquardt (README "Speed against accuracy of
// whole fits"): with dogleg, NIST MGH09, MGH10 and MGH17 from start 1 do not reach the certified
// values (measured: iteration limit, a null direction, an asymptote), while LM (nist_test.cc)
// does. Protects that such a failure is reported (a status other than ok), never a quiet answer.
TEST_F(SolverOptions, DoglegFailsHonestlyOnHardNistProblems) {
  for (const char* name : {"MGH09", "MGH10", "MGH17"}) {
    const nist::NistProblem np = Read(name);
    ASSERT_GT(np.n, 0);
    FitOptions o = Options(kSettings[0]);
    const FitResult lm = Fit(nist::MakeProblem(np, 1), o);
    o.trust_region = TrustRegion::kDogleg;
    const FitResult dl = Fit(nist::MakeProblem(np, 1), o);
    EXPECT_EQ(lm.status, FitStatus::kOk) << name << ": " << lm.message;
    double worst = 11;
    for (int j = 0; j < np.p; ++j) worst = std::min(worst, Lre(dl.parameters[j].value, np.certified[j]));
    if (dl.status == FitStatus::kOk) {
      EXPECT_GE(worst, kMinParamLre) << name << ": dogleg ok but wrong";
    }
    EXPECT_NE(dl.status, FitStatus::kOk) << name << " (if dogleg now solves it, revisit the default)";
  }
}

TEST_F(SolverOptions, NumericJacobianNeverAsksTheModelForOne) {
  const nist::NistProblem np = Read("Misra1a");
  ASSERT_GT(np.n, 0);
  Problem pb = nist::MakeProblem(np, 1);
  int with_jacobian = 0, without = 0;
  pb.model.eval = [inner = pb.model.eval, &with_jacobian, &without](const double* t, double* r, double* J) {
    ++(J != nullptr ? with_jacobian : without);
    return inner(t, r, J);
  };
  FitOptions o = Options(kSettings[0]);
  o.jacobian = JacobianMethod::kNumeric;
  const FitResult r = Fit(pb, o);
  ASSERT_EQ(r.status, FitStatus::kOk) << r.message;
  EXPECT_EQ(with_jacobian, 0);
  // Each Jacobian costs 2 evaluations per parameter beyond the residuals (central differences).
  EXPECT_GE(without, (1 + 2 * np.p) * r.solver.jacobian_evaluations);
}

}  // namespace
}  // namespace twistfit::fit
