// Two rules of analysis::FitTorsion that a one-line change would break without any other test
// noticing (issue 15's mutation review):
// 1. The derived quantities (torque_max, stiffness0, time_constant) get delta-method intervals
//    value -/+ t se with the TWO-SIDED quantile t = t_{dof', (1 + level)/2}, dof' the parameters'
//    interval degrees of freedom. Protected by the exact width (hi - lo) / (2 se) against Student
//    t quantiles from mpmath (not from the code under test): a quantile taken at `level`
//    (t_{297, 0.95} = 1.650 instead of t_{297, 0.975} = 1.968), at the wrong level or at the
//    wrong dof fails.
// 2. --model auto keeps the viscous term only when AICc(elastic) - AICc(viscoelastic) > 2
//    (Burnham & Anderson; torsion_fit.h). Protected by ramps whose viscous share grows step by
//    step so that the AICc difference d (taken from the two forced fits, the same fits the choice
//    makes) crosses 2: below it the choice must be elastic, above it viscoelastic. A margin of 0
//    (or anything outside the scenes' (d just below 2, d just above 2)) fails.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "synthetic.h"
#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::analysis {
namespace {

using testing::kTruth;
using testing::Plateau;
using testing::Ramp;

// Student t quantiles at 297 degrees of freedom, mpmath 1.3 at 30 digits (generated once):
//   findroot(lambda t: betainc(df/2, 1/2, 0, df/(df + t^2), regularized=True)/2 - (1 - p), 2)
constexpr double kT297_0975 = 1.96798352537621608491634632745;  // p = 0.975 (two-sided 95 %)
constexpr double kT297_095 = 1.65000030081136861892777590577;   // p = 0.95  (two-sided 90 %)

// (hi - lo) / (2 se) is t up to the rounding of value -/+ t se: value/se <= 1e4 here, so 1e-9
// relative is a few hundred times that rounding and a thousandth of the smallest change caught.
constexpr double kWidthRel = 1e-9;

TorsionFitOptions Viscoelastic(double level) {
  TorsionFitOptions o;
  o.a.fixed = kTruth.a;
  o.model = ModelChoice::kViscoelastic;
  o.engine.confidence_level = level;
  return o;
}

void ExpectWidthIsTwoSidedT(const DerivedQuantity& q, const char* name, double t) {
  ASSERT_TRUE(q.standard_error && q.ci) << name << ": " << q.note;
  EXPECT_FALSE(q.ci->one_sided) << name << ": " << q.note;
  const double half = 0.5 * (q.ci->upper - q.ci->lower) / *q.standard_error;
  EXPECT_NEAR(half, t, kWidthRel * t) << name;
  EXPECT_NEAR(0.5 * (q.ci->upper + q.ci->lower), q.value, 1e-12 * q.value) << name << ": symmetric";
}

TEST(DerivedIntervals, UseTheTwoSidedTQuantileOfTheLevel) {
  // 300 points, mu, G, eta free (a fixed): dof = 297; white noise, so no AR(1) correction.
  const auto test = Ramp(kTruth, 0.2, 0.3, 300, 0.002 * Plateau(), 5);
  for (const auto& [level, t] : {std::pair{0.95, kT297_0975}, std::pair{0.90, kT297_095}}) {
    SCOPED_TRACE("level " + std::to_string(level));
    const auto r = FitTorsion({test}, Viscoelastic(level));
    ASSERT_TRUE(r.usable()) << r.core.message;
    ASSERT_EQ(r.core.residual_diagnostics.correction, "none") << "the scene must have uncorrected intervals";
    ASSERT_EQ(r.core.dof, 297);
    ExpectWidthIsTwoSidedT(r.torque_max, "torque_max", t);
    ExpectWidthIsTwoSidedT(r.stiffness0, "stiffness0", t);
    ExpectWidthIsTwoSidedT(r.time_constant, "time_constant", t);
  }
}

TEST(DerivedIntervals, UnderTheAr1CorrectionUseTheParametersIntervalDof) {
  // Strongly correlated noise: the intervals use dof' = floor(n_eff) - p < dof, and the derived
  // quantities must use the same t as the parameters (the engine's t_quantile, pinned against
  // mpmath by tests/fit/ar1_test.cc).
  testing::Scene s;
  s.sigma = 0.002 * Plateau();
  s.rho = 0.8;
  s.seed = 3;
  const auto r = FitTorsion({testing::RampScene(s, 3.0, 0.2, 300)}, Viscoelastic(0.95));
  ASSERT_TRUE(r.core.usable() || r.core.status == fit::FitStatus::kNotIdentifiable) << r.core.message;
  ASSERT_EQ(r.core.residual_diagnostics.correction, "effective_sample_size");
  ASSERT_LT(r.core.interval_dof, r.core.dof);
  ExpectWidthIsTwoSidedT(r.torque_max, "torque_max", r.core.t_quantile);
  ExpectWidthIsTwoSidedT(r.stiffness0, "stiffness0", r.core.t_quantile);
  ExpectWidthIsTwoSidedT(r.time_constant, "time_constant", r.core.t_quantile);
}

// The ramps of the model-choice threshold: a weak viscous term eta (Pa s) at seed 1 and 0.2 %
// noise gives d from about 1.0 (eta = 240) to 4.7 (eta = 380), rising smoothly with eta.
TEST(ModelChoice, KeepsTheViscousTermExactlyWhenAiccDropsByMoreThanTwo) {
  int below = 0, above = 0;
  for (const double eta : {240.0, 260.0, 280.0, 300.0, 320.0, 340.0}) {
    model::Params p = kTruth;
    p.eta = eta;
    const auto test = Ramp(p, 0.2, 0.3, 300, 0.002 * Plateau(), 1);
    TorsionFitOptions o;
    o.a.fixed = kTruth.a;
    o.model = ModelChoice::kElastic;
    const auto el = FitTorsion({test}, o);
    o.model = ModelChoice::kViscoelastic;
    const auto ve = FitTorsion({test}, o);
    o.model = ModelChoice::kAuto;
    const auto chosen = FitTorsion({test}, o);
    ASSERT_TRUE(el.core.aicc && ve.core.aicc) << "eta " << eta;
    const double d = *el.core.aicc - *ve.core.aicc;
    SCOPED_TRACE("eta " + std::to_string(eta) + ": d = " + std::to_string(d) + ", " + chosen.model_reason);
    if (d > 2) {
      ++above;
      EXPECT_EQ(chosen.model_name, "viscoelastic");
      EXPECT_NE(chosen.model_reason.find("AICc lower by"), std::string::npos);
    } else {
      below += d > 0;
      EXPECT_EQ(chosen.model_name, "elastic");
      EXPECT_NE(chosen.model_reason.find("a decrease of more than 2 is needed"), std::string::npos);
    }
    EXPECT_NEAR(*chosen.core.aicc, d > 2 ? *ve.core.aicc : *el.core.aicc, 1e-9 * std::fabs(*el.core.aicc))
        << "the choice is one of the two forced fits";
  }
  // The scenes must straddle the threshold closely, or the test would not see its value.
  EXPECT_GE(below, 2) << "scenes with 0 < d <= 2";
  EXPECT_GE(above, 2) << "scenes with d > 2";
}

}  // namespace
}  // namespace twistfit::analysis
