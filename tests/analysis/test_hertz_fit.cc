// What a fit under --hertz says (analysis/hertz_fit.h), on synthetic data with known truth
// (tests/analysis/synthetic.h, the seed's Fig. 3 parameters):
//  - E* from G (nu=): mu and G are confounded along (mu l, G l^3, eta l^3). Protected: the
//    status is not ok, mu/G/eta carry no interval, the warning names the confounding with the
//    determined combination mu G^(-1/3) (checked against the truth's) and the stiffness the tie
//    imposes (2 P R (1 - nu), the closed form from a^3 = 3 P R (1 - nu)/(8 G)), the family range
//    contains the truth, and the advice no longer recommends nu= but a measured a or Estar=.
//    What the family leaves determined (torque_max, time_constant) keeps the interval of the fit
//    held at its G: checked against a refit with G fixed (the engine's covariance), so a wrong
//    inverse or scale in HeldAtG fails (x4 on the covariance tried).
//    Holding G (--fix) makes the rest determined: no confounding is claimed then.
//  - E* given (Estar=): the contact radius is reported with its interval. Protected: the value
//    against a = (3 P R/(4 E*))^(1/3) (Johnson 1985, Eq. 4.22) computed here with std::pow, and the
//    interval against the delta method da/dP = a/(3 P) with se(P) the standard error of the mean
//    load (so a wrong exponent, 1/2 instead of 1/3, fails the interval); constant P: no interval.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "synthetic.h"
#include "twistfit/analysis/hertz_fit.h"
#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/common/format.h"
#include "twistfit/model/torsion.h"

namespace twistfit::analysis {
namespace {

using testing::kP;
using testing::kTruth;
using testing::Ramp;

constexpr double kPlateau = 0.0159;  // N.m, seed Fig. 3

bool Contains(const std::vector<std::string>& ws, const std::string& s) {
  for (const auto& w : ws)
    if (w.find(s) != std::string::npos) return true;
  return false;
}

// A ramp whose radius follows Hertz with E* = 2 G/(1 - nu) at the truth's G (consistent data).
// `G` (optional): what the options say about G (held, bounded).
TorsionFitResult ConfoundedFit(ModelChoice model, const ParameterSetting& G = {}) {
  const HertzTie h{0.0175, 0.3, 0};
  model::Params p = kTruth;
  p.a = std::cbrt(3 * kP * h.R * (1 - h.nu) / (8 * p.G));
  TorsionFitOptions o;
  o.hertz = h;
  o.model = model;
  o.G = G;
  o.torque_offset = TorsionFitOptions::Offset::kNone;
  return FitTorsion({Ramp(p, 0.2, 0.3, 300, 0.005 * kPlateau, 8)}, o);
}

TEST(HertzFit, ModulusFromGIsNamedAsConfoundingWithNumbers) {
  for (const ModelChoice m : {ModelChoice::kViscoelastic, ModelChoice::kAuto}) {
    const auto r = ConfoundedFit(m);
    EXPECT_NE(r.status, "ok");
    EXPECT_FALSE(r.usable());
    for (const auto& q : r.core.parameters)
      if (q.name == "mu" || q.name == "G" || (q.name == "eta" && q.status != fit::ParameterStatus::kFixed)) {
        EXPECT_FALSE(q.ci.has_value()) << q.name;
        EXPECT_FALSE(q.standard_error.has_value()) << q.name;
      }
    EXPECT_FALSE(r.stiffness0.ci.has_value());
    // The range along the family contains the truth (the data are consistent with it).
    bool mu_range = false;
    for (const auto& rg : r.ranges)
      if (rg.name == "mu") {
        mu_range = true;
        EXPECT_LT(rg.lo, kTruth.mu);
        EXPECT_GT(rg.hi, kTruth.mu);
      }
    EXPECT_TRUE(mu_range);
    ASSERT_TRUE(Contains(r.warnings, "mu and G are confounded"));

    // The determined combination: mu G^(-1/3) at the fit equals the truth's to the noise.
    const double k = r.core.parameter("mu").value / std::cbrt(r.core.parameter("G").value);
    EXPECT_NEAR(k / (kTruth.mu / std::cbrt(kTruth.G)), 1, 0.01);
    // The stiffness the tie imposes, 2 P R (1 - nu) (here P is the truth's constant load).
    EXPECT_TRUE(Contains(r.warnings, "= " + FormatHuman(2 * kP * 0.0175 * 0.7) + " N.m/rad"));
    EXPECT_NEAR(r.stiffness0.value, 2 * kP * 0.0175 * 0.7, 1e-9);
    EXPECT_TRUE(Contains(r.warnings, "Estar="));
    // What is determined keeps an interval that covers the truth (from the fit held at its G).
    const double a = std::cbrt(3 * kP * 0.0175 * 0.7 / (8 * kTruth.G));
    ASSERT_TRUE(r.torque_max.ci.has_value());
    EXPECT_LT(r.torque_max.ci->lower, 3 * std::numbers::pi * kTruth.mu * kP * a / 16);
    EXPECT_GT(r.torque_max.ci->upper, 3 * std::numbers::pi * kTruth.mu * kP * a / 16);
    EXPECT_LT(r.torque_max.ci->upper - r.torque_max.ci->lower, 0.01 * r.torque_max.value);
    if (r.model_name == "viscoelastic") {
      ASSERT_TRUE(r.time_constant.ci.has_value());
      EXPECT_LT(r.time_constant.ci->lower, kTruth.eta / kTruth.G);
      EXPECT_GT(r.time_constant.ci->upper, kTruth.eta / kTruth.G);
    }
    // ... and it is the interval of a refit with G held at the fitted value (the engine's own
    // covariance with G fixed; the refit has one dof more, so the half-widths agree to ~1/n).
    ParameterSetting held;
    held.fixed = r.core.parameter("G").value;
    const auto h = ConfoundedFit(m, held);
    ASSERT_TRUE(h.torque_max.ci.has_value());
    auto half = [](const auto& q) { return (q.ci->upper - q.ci->lower) / 2; };
    EXPECT_NEAR(half(r.torque_max) / half(h.torque_max), 1, 0.02);
    if (r.model_name == "viscoelastic" && h.time_constant.ci.has_value()) {
      EXPECT_NEAR(half(r.time_constant) / half(h.time_constant), 1, 0.02);
    }
  }
}

TEST(HertzFit, ABoundOnTheFamilyIsNotIdentifiableNotAtBound) {
  // G's lower bound above the data start (13 kPa here): the start is pulled onto the bound and the
  // bound, not the data, holds the point on the family (the engine sees G at its bound, not a
  // null direction, and JudgeFit says at_bound): still not identifiable, and said so.
  ParameterSetting G;
  G.lower = 1e5;
  const auto r = ConfoundedFit(ModelChoice::kViscoelastic, G);
  EXPECT_EQ(r.status, "not_identifiable");
  EXPECT_TRUE(Contains(r.warnings, "G sits at its bound"));
  EXPECT_FALSE(r.core.parameter("mu").ci.has_value());
}

TEST(HertzFit, HoldingGResolvesTheConfounding) {
  ParameterSetting G;
  G.fixed = kTruth.G;
  const auto r = ConfoundedFit(ModelChoice::kViscoelastic, G);
  EXPECT_FALSE(Contains(r.warnings, "confounded"));
  EXPECT_TRUE(r.ranges.empty());
  ASSERT_TRUE(r.core.parameter("mu").ci.has_value());
  EXPECT_LT(r.core.parameter("mu").ci->lower, kTruth.mu);
  EXPECT_GT(r.core.parameter("mu").ci->upper, kTruth.mu);
}

TEST(HertzFit, NotIdentifiableAdviceRecommendsAnIndependentModulus) {
  const auto r = FitTorsion({Ramp(kTruth, 0.2, 0.3, 100, 0.005 * kPlateau, 3)}, TorsionFitOptions{});
  ASSERT_EQ(r.status, "not_identifiable");
  EXPECT_TRUE(Contains(r.warnings, "--hertz R=35mm,Estar=5MPa"));
  EXPECT_FALSE(Contains(r.warnings, "Hertz (--hertz R=35mm,nu=0.3)"));
}

TEST(HertzFit, RadiusWithEstarAgainstTheClosedForm) {
  // Per-point loads with 0.5 % scatter; the torque follows each point's own Hertz radius.
  const HertzTie h{0.0175, 0, 5e6};
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto t = Ramp(kTruth, 0.2, 0.3, 300, 0, 1);
  for (std::size_t i = 0; i < t.P_N.size(); ++i) {
    t.P_N[i] = kP * (1 + 0.005 * noise(rng));
    model::Params p = kTruth;
    p.a = std::pow(3 * t.P_N[i] * h.R / (4 * h.Estar), 1.0 / 3);
    t.torque_Nm[i] = model::TwistMoment(p, t.P_N[i], t.beta_rad[i], t.omega_rad_s[i], model::Evaluator::kExact).total +
                     0.005 * kPlateau * noise(rng);
  }
  TorsionFitOptions o;
  o.hertz = h;
  o.torque_offset = TorsionFitOptions::Offset::kNone;
  const auto r = FitTorsion({t}, o);
  ASSERT_TRUE(r.hertz_a.has_value());
  double mean = 0, ss = 0;
  for (const double P : t.P_N) mean += P / 300;
  for (const double P : t.P_N) ss += (P - mean) * (P - mean);
  const double a = std::pow(3 * mean * h.R / (4 * h.Estar), 1.0 / 3);
  const double se = a / 3 * std::sqrt(ss / 299 / 300) / mean;
  EXPECT_NEAR(r.hertz_a->value / a, 1, 1e-14);
  ASSERT_TRUE(r.hertz_a->ci.has_value());
  const double tq = r.core.t_quantile;
  ASSERT_GT(tq, 1.9);
  EXPECT_NEAR(r.hertz_a->ci->lower, a - tq * se, 1e-6 * tq * se);
  EXPECT_NEAR(r.hertz_a->ci->upper, a + tq * se, 1e-6 * tq * se);
  // Nothing else changed: mu and G come with intervals (they are identifiable with E* given).
  EXPECT_TRUE(r.core.parameter("mu").ci.has_value());
  const auto j = ToJson(r, {"x"});
  EXPECT_EQ(j["parameters"]["a"]["status"], "derived");
  EXPECT_EQ(j["parameters"]["a"]["ci95"][1].get<double>(), r.hertz_a->ci->upper);
}

TEST(HertzFit, RadiusWithConstantLoadHasNoInterval) {
  const DerivedQuantity q = HertzContactRadius(HertzTie{0.0175, 0, 5e6}, std::vector<double>(10, 20.0), 2.0);
  EXPECT_NEAR(q.value / std::pow(3 * 20.0 * 0.0175 / (4 * 5e6), 1.0 / 3), 1, 1e-15);
  EXPECT_FALSE(q.ci.has_value());
  EXPECT_NE(q.note.find("treated as exact"), std::string::npos);
}

}  // namespace
}  // namespace twistfit::analysis
