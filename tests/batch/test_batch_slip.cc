// Protects `batch --command slip` at the library level (batch/slip_command.cc) and the one
// meaning of --hertz (analysis/hertz_option.h) that fit, slip and the batch share:
// - the registry holds "slip"; its Run is a pure function of (bytes, options) whose summary
//   fields come from the slip report: mu, a and the sliding torque against the truth of the
//   exact-model ramp (seed Fig. 3: mu 0.27, a 5 mm, P 20.05 N, M_slip = 3 pi mu P a/16, seed
//   Eq. 13), intervals that cover it, a standard uncertainty for the group weights;
// - a ramp that stops short of slip is a failed sample (no_full_slip, the reason, no mu);
// - the option checks (no radius, an option of another command, nu without Estar) are
//   UsageErrors, so that a batch rejects the manifest row before any work;
// - --hertz R= is each fruit's radius: R_rel = R/2 for two fruits, R for a fruit on a plate
//   (Johnson 1985, Contact Mechanics, Eq. 4.22 with 1/R_rel = 1/R1 + 1/R2), in both fit's tie
//   and slip's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "twistfit/analysis/hertz_option.h"
#include "twistfit/batch/command.h"
#include "twistfit/common/error.h"
#include "twistfit/model/torsion.h"

namespace twistfit::batch {
namespace {

const model::Params kTruth{0.27, 3.42e6, 6658.0, 5e-3};
constexpr double kP = 20.05;
const double kScale = kTruth.mu * kP / (kTruth.G * kTruth.a * kTruth.a);  // twist scale, 0.063 rad

// A TRIOS text export of a ramp to x_end twist scales, 30 points at rest first (the offset's).
std::string TriosRamp(double x_end, int n = 400) {
  std::string s = "Filename\tslip\n[step]\nTorsion ramp - 1\nTorque\tDisplacement\tVelocity\tStep time\tAxial force\n"
                  "\xC2\xB5N.m\trad\trad/s\ts\tN\n";
  const double omega = 0.05, beta_max = x_end * kScale;
  char buf[160];
  for (int i = 0; i < n; ++i) {
    const int k = i - 30;
    const double beta = k <= 0 ? 0.0 : beta_max * k / (n - 31), w = k < 0 ? 0.0 : omega;
    const double M = k < 0 ? 0.0 : model::TwistMoment(kTruth, kP, beta, w, model::Evaluator::kExact).total;
    std::snprintf(buf, sizeof buf, "%.10g\t%.10e\t%g\t%.6g\t%.6g\n", M * 1e6, beta, w, i * 0.01, kP);
    s += buf;
  }
  return s;
}

const Estimate& Of(const SampleResult& r, const char* q) {
  for (std::size_t k = 0; k < kQuantities.size(); ++k)
    if (std::string(kQuantities[k]) == q) return r.estimates[k];
  throw std::logic_error(q);
}

TEST(BatchSlip, RegisteredByName) {
  ASSERT_NE(FindCommand("slip"), nullptr);
  EXPECT_EQ(FindCommand("slip"), &SlipCommand());
  EXPECT_EQ(CommandNames(), "fit, slip");
}

TEST(BatchSlip, SummaryFromTheSlipReportAgainstTheTruth) {
  const std::string bytes = TriosRamp(4.5);
  const OptionSet o = {{"a", "5mm"}, {"a_sd", "0.1mm"}};
  SlipCommand().Check(o);
  const SampleResult r = SlipCommand().Run(bytes, "ramp.txt", o);
  ASSERT_EQ(r.status, "ok") << r.message;
  const Estimate& mu = Of(r, "mu");
  ASSERT_TRUE(mu.value && mu.lo && mu.hi && mu.se);
  EXPECT_NEAR(*mu.value, kTruth.mu, 1e-3 * kTruth.mu);  // noise-free: the plateau correction leaves ~1e-5
  EXPECT_LT(*mu.lo, kTruth.mu);
  EXPECT_GT(*mu.hi, kTruth.mu);
  EXPECT_NEAR(*mu.se / *mu.value, 0.1 / 5, 2e-3) << "a's 2 % dominates";
  const Estimate& a = Of(r, "a");
  EXPECT_EQ(*a.value, 5e-3);
  const double M = 3 * std::numbers::pi * kTruth.mu * kP * kTruth.a / 16;  // seed Eq. 13
  const Estimate& T = Of(r, "torque_max_Nm");
  EXPECT_NEAR(*T.value, M, 1e-3 * M);
  EXPECT_FALSE(Of(r, "G").value) << "slip determines no G";
  EXPECT_EQ(r.model, "slip");
  ASSERT_TRUE(r.n);
  EXPECT_GT(*r.n, 200);
  EXPECT_FALSE(r.curve.beta_rad.empty());
  const auto j = nlohmann::json::parse(r.report);
  EXPECT_EQ(j["schema"], "twistfit.slip/1");
  EXPECT_EQ(j["files"][0], "ramp.txt");
  // a pure function: the same bytes and options give the same result, byte for byte
  const SampleResult again = SlipCommand().Run(bytes, "ramp.txt", o);
  EXPECT_EQ(again.report, r.report);
  EXPECT_EQ(SummaryText(again), SummaryText(r));
}

TEST(BatchSlip, ShortRampIsAFailedSampleWithItsReason) {
  const SampleResult r = SlipCommand().Run(TriosRamp(0.3), "short.txt", {{"a", "5mm"}});
  EXPECT_EQ(r.status, "no_full_slip");
  EXPECT_NE(r.message.find("no full slip"), std::string::npos) << r.message;
  EXPECT_FALSE(Of(r, "mu").value) << "no headline mu without full slip";
  const SampleResult bad = SlipCommand().Run("Filename\tx\n[step]\nA\nDisplacement\tAxial force\nrad\tN\n0\t1\n", "x.txt",
                                             {{"a", "5mm"}});
  EXPECT_TRUE(bad.status == "invalid_input" || bad.status == "unreadable") << bad.status;
  EXPECT_FALSE(bad.message.empty());
}

TEST(BatchSlip, OptionErrorsAreUsageErrors) {
  EXPECT_THROW(SlipCommand().Check({}), UsageError);  // no contact radius
  EXPECT_THROW(SlipCommand().Check({{"a_sd", "0.1mm"}}), UsageError);
  EXPECT_THROW(SlipCommand().Check({{"a", "5mm"}, {"hertz", "R=35mm,Estar=2MPa"}}), UsageError);
  EXPECT_THROW(SlipCommand().Check({{"hertz", "R=35mm,nu=0.3"}}), UsageError);  // slip has no G
  EXPECT_THROW(SlipCommand().Check({{"a", "5mm"}, {"window", "0.3:0.1"}}), UsageError);
  try {
    SlipCommand().Check({{"a", "5mm"}, {"model", "elastic"}});
    ADD_FAILURE() << "--model accepted by slip";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--model (model) is not an option of `batch --command slip`"), std::string::npos)
        << e.what();
  }
  SlipCommand().Check({{"hertz", "R=35mm,Estar=2MPa,plate,Estar_sd=0.2MPa"}, {"window", "8deg:16deg"}, {"level", "0.9"}});
  EXPECT_THROW(FitCommand().Check({{"window", "0:1"}}), UsageError) << "window is slip's";
}

TEST(HertzOption, RIsEachFruitsRadius) {
  const analysis::HertzOption two = analysis::ParseHertzOption("R=35mm,Estar=2MPa");
  EXPECT_EQ(two.R, 0.035);
  EXPECT_EQ(two.RelativeRadius(), 0.0175);
  EXPECT_EQ(analysis::FitHertzTie(two).R, 0.0175) << "fit: two fruits of radius R, R_rel = R/2";
  EXPECT_EQ(analysis::FitHertzTie(two).Estar, 2e6);
  const analysis::HertzOption plate = analysis::ParseHertzOption("R=35mm,nu=0.3,plate");
  EXPECT_EQ(analysis::FitHertzTie(plate).R, 0.035) << "a fruit on a plate: R_rel = R";
  EXPECT_EQ(analysis::FitHertzTie(plate).nu, 0.3);
  const analysis::SlipHertz s = analysis::SlipHertzOf(analysis::ParseHertzOption("R=35mm,Estar=2MPa,R_sd=1mm"));
  EXPECT_EQ(s.R, 0.035);
  EXPECT_FALSE(s.plate);
  EXPECT_EQ(s.R_sd, 1e-3);
  for (const char* bad : {"R=35mm", "Estar=2MPa", "R=35mm,Estar=2MPa,nu=0.3", "R=-1mm,Estar=2MPa", "R=35mm,nu=0.5",
                          "R=35mm,Estar=2MPa,flat", "R=35mm,Estar=2MPa,R_sd=-1mm"})
    EXPECT_THROW(analysis::ParseHertzOption(bad), UsageError) << bad;
  EXPECT_THROW(analysis::FitHertzTie(analysis::ParseHertzOption("R=35mm,Estar=2MPa,Estar_sd=1MPa")), UsageError)
      << "fit does not propagate the sds";
}

}  // namespace
}  // namespace twistfit::batch
