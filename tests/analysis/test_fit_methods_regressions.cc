// Regressions found by the fit-method study (apps/studies/fit_methods.cc, issue 13). Each test
// is a replicate the study ran, rebuilt from its seed (the study's seed formula: 20261215 +
// 1000003 * cell + rep), and protects the verdict the tool must give on it.
#include <gtest/gtest.h>

#include <string>

#include "synthetic.h"
#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::analysis {
namespace {

using testing::kTruth;

TorsionFitOptions Forced(model::Evaluator e) {
  TorsionFitOptions o;
  o.a.fixed = kTruth.a;  // --a 5mm
  o.model = ModelChoice::kViscoelastic;
  o.evaluator = e;
  return o;
}

// Quarter oscillation 0.3 sin(2 pi t), 250 points, noise 5 % of the plateau (study cell 17, rep 0).
TorsionTest Cell17() { return testing::QuarterPeriod(kTruth, 0.3, 1.0, 250, 0.05 * testing::Plateau(), 37261266u); }

// Protects: a fit forced onto the seed's route (--evaluator lubkin: GSL K(k), E(k) of the modulus,
// Newton that fails beyond x ~ 1.2, Eq. 12 cancelling near full stick) is never `ok` when that
// curve is not the exact one at the solution. Before the fix this replicate came out `ok`, no
// warning, with G 95 % low and mu 12 % high: a confident wrong answer.
TEST(FitMethodsRegression, LubkinFitThatIsNotTheExactCurveIsNotOk) {
  const TorsionFitResult r = FitTorsion({Cell17()}, Forced(model::Evaluator::kLubkin));
  EXPECT_NE(r.status, "ok") << "mu " << r.core.parameter("mu").value << " G " << r.core.parameter("G").value;
  EXPECT_EQ(r.status, "outside_validity");
  bool named = false;
  for (const auto& w : r.warnings) named = named || w.find("lubkin") != std::string::npos;
  EXPECT_TRUE(named) << "the warning must name the evaluator";
}

// The same data with the exact curve: ok, and the intervals cover the truth (so the verdict above
// is about the evaluator, not the data).
TEST(FitMethodsRegression, SameDataWithTheExactCurveIsOkAndRight) {
  const TorsionFitResult r = FitTorsion({Cell17()}, Forced(model::Evaluator::kFast));
  ASSERT_EQ(r.status, "ok");
  for (const auto& [name, truth] : {std::pair{"mu", kTruth.mu}, {"G", kTruth.G}, {"eta", kTruth.eta}}) {
    const auto& q = r.core.parameter(name);
    ASSERT_TRUE(q.ci.has_value()) << name;
    EXPECT_LE(q.ci->lower, truth) << name;
    EXPECT_GE(q.ci->upper, truth) << name;
  }
}

}  // namespace
}  // namespace twistfit::analysis
