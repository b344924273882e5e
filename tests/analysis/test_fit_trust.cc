// What `ok` means (issue 8): a fit whose model does not describe the data, or whose answer sits
// at a bound, must not come back `ok`; right data must stay `ok`, also under AR(1) noise.
// Protects: the lack-of-fit check (lack_of_fit.h: the model-free noise estimate, the residual
// runs condition, the no-signal F test) and the at_bound status of FitTorsion.
// Wrong-physics curves are ramps of 300 points to 0.3 rad with 1.5 % noise of the plateau, as in
// the issue; the model-free noise estimate is checked against the closed form g_h(rho) of
// AR(1) noise (lack_of_fit.h) on pure noise, where the answer is known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "synthetic.h"
#include "twistfit/analysis/lack_of_fit.h"
#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::analysis {
namespace {

using testing::kP;
using testing::kTruth;
constexpr double kPlateau = 0.0159;  // N.m, 3 pi/16 mu P a of the truth
const double kMmax = 3 * std::numbers::pi / 16 * kTruth.mu * kP * kTruth.a;

std::vector<double> Ar1(unsigned seed, int n, double sigma, double rho) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> z(0, 1);
  std::vector<double> e(static_cast<std::size_t>(n));
  double prev = sigma * z(g);
  e[0] = prev;
  for (int i = 1; i < n; ++i) e[i] = prev = rho * prev + sigma * std::sqrt(1 - rho * rho) * z(g);
  return e;
}

// A ramp beta = 0 .. 0.3 rad at 0.05 rad/s whose torque is curve(beta) + AR(1) noise.
TorsionTest CurveRamp(const std::function<double(double)>& curve, double sigma, double rho, unsigned seed, int n = 300) {
  const auto e = Ar1(seed, n, sigma, rho);
  TorsionTest t;
  t.source = "synthetic";
  for (int i = 0; i < n; ++i) {
    const double beta = 0.3 * i / (n - 1);
    t.beta_rad.push_back(beta);
    t.omega_rad_s.push_back(0.05);
    t.P_N.push_back(kP);
    t.time_s.push_back(beta / 0.05);
    t.torque_Nm.push_back(curve(beta) + e[static_cast<std::size_t>(i)]);
  }
  return t;
}

double Truth(double beta) { return model::TwistMoment(kTruth, kP, beta, 0.05, model::Evaluator::kExact).total; }

TorsionFitResult FitA(const TorsionTest& t) {
  TorsionFitOptions o;
  o.a.fixed = kTruth.a;
  return FitTorsion({t}, o);
}

TEST(ModelFreeNoise, MatchesTheClosedFormOfAr1Noise) {
  // Pure noise on a straight line (no curvature): the scatter about neighbours at distance h is
  // sigma^2 g_h(rho) exactly in expectation; 20000 points give ~1 % on the sd.
  for (const double rho : {0.0, 0.6, 0.9}) {
    const auto e = Ar1(5, 20000, 1.0, rho);
    std::vector<double> beta(e.size()), y(e.size());
    for (std::size_t i = 0; i < e.size(); ++i) beta[i] = 1e-3 * static_cast<double>(i), y[i] = 2 * beta[i] + e[i];
    const NoiseProfile np = ModelFreeNoise({{beta.data(), y.data(), y.size()}});
    EXPECT_NEAR(np.sd_lag1, std::sqrt(LagFactor(1, rho)), 0.03 * std::sqrt(LagFactor(1, rho))) << rho;
    EXPECT_NEAR(np.sd_lag2, std::sqrt(LagFactor(2, rho)), 0.03 * std::sqrt(LagFactor(2, rho))) << rho;
    EXPECT_NEAR(np.rho, rho, 0.05) << rho;
  }
  // g_1(0.9) = 1 + 0.9^2/3 - 4 (0.9)/3 = 0.07 (by hand).
  EXPECT_NEAR(LagFactor(1, 0.9), 1 + 0.81 / 3 - 1.2, 1e-15);
}

TEST(LackOfFit, RightDataStayOkWithWhiteAndAr1Noise) {
  // The coverage study's designs: ramp at 2 % noise, i.i.d. and AR(1) rho = 0.9.
  for (unsigned seed = 1; seed <= 10; ++seed)
    for (const double rho : {0.0, 0.9}) {
      const auto r = FitA(CurveRamp(Truth, 0.02 * kPlateau, rho, seed));
      EXPECT_EQ(r.status, "ok") << "seed " << seed << " rho " << rho << ": ratio " << r.lack_of_fit.ratio;
      EXPECT_FALSE(r.lack_of_fit.misfit);
      EXPECT_FALSE(r.lack_of_fit.no_signal);
    }
}

struct WrongPhysics {
  const char* name;
  std::function<double(double)> curve;
  int n = 300;
};

class WrongPhysicsIsPoorFit : public ::testing::TestWithParam<int> {};

TEST_P(WrongPhysicsIsPoorFit, NotOk) {
  const WrongPhysics cases[] = {
      {"Coulomb step", [](double b) { return b > 0.01 ? kMmax : 0.0; }},
      {"stick-slip sawtooth", [](double b) { return kMmax * (0.8 + 0.2 * std::fmod(b, 0.05) / 0.05); }},
      // Close to the master curve: at 300 points 1 in 10 stays within the noise; 1000 points.
      {"bilinear elastic-plastic", [](double b) { return std::min(2.28 * b, kMmax); }, 1000},
      {"hardening", [](double b) { return 2.28 * b * (1 + 10 * b); }},
      {"pure noise", [](double) { return 0.0; }},
  };
  const WrongPhysics& c = cases[GetParam()];
  int ok = 0, poor = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto r = FitA(CurveRamp(c.curve, 0.015 * kPlateau, 0.0, 100 + seed, c.n));
    ok += r.status == "ok";
    poor += r.lack_of_fit.misfit || r.lack_of_fit.no_signal;
    if (r.status == "poor_fit") {
      ASSERT_FALSE(r.warnings.empty());
      bool said = false;
      for (const auto& w : r.warnings) said |= w.rfind("poor fit:", 0) == 0;
      EXPECT_TRUE(said) << c.name;
    }
  }
  EXPECT_EQ(ok, 0) << c.name;
  EXPECT_GE(poor, 4) << c.name;  // the lack-of-fit check itself fires, not only another status
}

INSTANTIATE_TEST_SUITE_P(Cases, WrongPhysicsIsPoorFit, ::testing::Range(0, 5));

TEST(AtBound, MuAtItsLowerBoundIsNotOk) {
  // --P 20kN on a file whose channel reads 20 N (issue 8): mu runs to its lower bound 1e-3.
  TorsionTest t = CurveRamp(Truth, 0.015 * kPlateau, 0.0, 7);
  for (auto& P : t.P_N) P = 20e3;
  TorsionFitOptions o;
  o.a.fixed = kTruth.a;
  o.mu.lower = 0.2;  // a bound the data push against
  const auto r = FitTorsion({CurveRamp([](double b) { return 0.5 * Truth(b); }, 0.015 * kPlateau, 0.0, 7)}, o);
  EXPECT_NE(r.status, "ok");
  EXPECT_EQ(r.core.parameter("mu").status, fit::ParameterStatus::kAtBound);
  EXPECT_FALSE(r.usable());
  const auto r2 = FitA(t);
  EXPECT_NE(r2.status, "ok");
}

}  // namespace
}  // namespace twistfit::analysis
