// The scene generators of tests/analysis/synthetic.h (the stability map's and the regression
// tests' data) against independent facts: the closed-form Masing rule of ../shared/docs/model.md (computed
// here from TwistMoment, not from PredictHistory), the closed loop of a full cycle, the reach into
// slip, the AR(1) noise's lag-1 autocorrelation, determinism in the seed, and the shape of each
// wrong-physics scene. If a generator drifts, every map cell and regression test built on it lies.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "synthetic.h"

namespace twistfit::testing {
namespace {

double LoadingElastic(double beta) {
  const double s = beta >= 0 ? 1 : -1;
  return s * model::TwistMoment(kTruth, kP, std::fabs(beta), 0, model::Evaluator::kExact).elastic;
}

TEST(Synthetic, RampReachesTheRequestedDimensionlessTwist) {
  Scene s;
  const auto t = RampScene(s, 0.7, 0.05, 50);
  ASSERT_EQ(t.beta_rad.size(), 50u);
  EXPECT_NEAR(model::DimensionlessTwist(kTruth, kP, t.beta_rad.back()), 0.7, 1e-14);
  EXPECT_DOUBLE_EQ(t.torque_Nm.back(), model::TwistMoment(kTruth, kP, t.beta_rad.back(), 0.05, model::Evaluator::kExact).total);
}

// ../shared/docs/model.md: unloading from (beta*, M*) follows M* - 2 M_load((beta* - beta)/2), and the
// unloading branch from beta* meets the virgin curve at -beta* (moment -M*).
TEST(Synthetic, UnloadingBranchFollowsTheMasingRuleFromItsTurningPoint) {
  Scene s;
  s.truth.eta = 0;  // elastic: the rule itself, without the viscous term
  const double xs = 1.5, beta_star = xs * TwistScale();
  const auto t = UnloadingScene(s, xs, 1.0, 201);
  ASSERT_EQ(t.beta_rad.size(), 201u);
  EXPECT_NEAR(t.beta_rad.front(), beta_star, 1e-12);
  const double Mstar = LoadingElastic(beta_star);
  EXPECT_NEAR(t.torque_Nm.front(), Mstar, 1e-15);
  for (std::size_t i = 0; i < t.beta_rad.size(); i += 20) {
    const double expect = Mstar - 2 * LoadingElastic((beta_star - t.beta_rad[i]) / 2);
    EXPECT_NEAR(t.torque_Nm[i], expect, 1e-13) << i;
  }
  EXPECT_NEAR(t.beta_rad.back(), -beta_star, 1e-12);
  EXPECT_NEAR(t.torque_Nm.back(), -Mstar, 1e-13);
  EXPECT_LT(t.omega_rad_s[t.beta_rad.size() / 2], 0);
}

// Memory rule: after a full cycle 0 -> A -> -A -> A the loop has closed and the moment is the
// virgin curve's again, at A and beyond.
TEST(Synthetic, FullCycleClosesItsLoop) {
  Scene s;
  s.truth.eta = 0;
  const double A = 1.2 * TwistScale();
  const auto t = Synthesize(PiecewiseHistory({A, -A, 1.5 * A}, 0.05, 1201), s);
  EXPECT_NEAR(t.beta_rad.back(), 1.5 * A, 1e-12);
  EXPECT_NEAR(t.torque_Nm.back(), LoadingElastic(1.5 * A), 1e-13);
}

TEST(Synthetic, ThreeCyclesHaveSixReversals) {
  Scene s;
  const auto t = CyclesScene(s, 1.0, 1.0, 3, 900);
  int reversals = 0;
  for (std::size_t i = 2; i < t.beta_rad.size(); ++i)
    reversals += (t.beta_rad[i] - t.beta_rad[i - 1]) * (t.beta_rad[i - 1] - t.beta_rad[i - 2]) < 0;
  EXPECT_EQ(reversals, 6);
}

TEST(Synthetic, NoiseIsSeededAndAr1HasItsAutocorrelation) {
  Scene s;
  s.sigma = 1e-3, s.rho = 0.9, s.seed = 42;
  const auto a = RampScene(s, 3, 0.05, 4000), b = RampScene(s, 3, 0.05, 4000);
  EXPECT_EQ(a.torque_Nm, b.torque_Nm);
  s.sigma = 0;
  const auto clean = RampScene(s, 3, 0.05, 4000);
  std::vector<double> e(a.beta_rad.size());
  for (std::size_t i = 0; i < e.size(); ++i) e[i] = a.torque_Nm[i] - clean.torque_Nm[i];
  double c0 = 0, c1 = 0;
  for (std::size_t i = 0; i < e.size(); ++i) c0 += e[i] * e[i], c1 += i ? e[i] * e[i - 1] : 0;
  EXPECT_NEAR(c1 / c0, 0.9, 0.03);                  // sd of the estimate ~ sqrt((1-rho^2)/n) = 0.007
  EXPECT_NEAR(std::sqrt(c0 / static_cast<double>(e.size())), 1e-3, 2e-4);  // marginal sd (n_eff ~ 200)
}

TEST(Synthetic, OffsetDriftAndChannelSign) {
  Scene s;
  s.torque_offset = 1e-4, s.P_drift = 0.2, s.P_channel_factor = -1;
  const auto t = RampScene(s, 2, 0.05, 11);
  EXPECT_DOUBLE_EQ(t.P_N.front(), -kP);
  EXPECT_NEAR(t.P_N.back(), -1.2 * kP, 1e-12);
  // At rest the moment is the viscous jump (16/3) eta omega a^3 (../shared/docs/model.md) plus the offset.
  EXPECT_NEAR(t.torque_Nm.front(), 1e-4 + 16.0 / 3 * kTruth.eta * 0.05 * std::pow(kTruth.a, 3), 1e-17);
  EXPECT_NEAR(t.torque_Nm.back(), 1e-4 + model::TwistMoment(kTruth, 1.2 * kP, t.beta_rad.back(), 0.05, model::Evaluator::kExact).total, 1e-15);
}

TEST(Synthetic, FileDefects) {
  Scene s;
  const auto t = RampScene(s, 2, 0.05, 30);
  const auto rev = ReversedTimeStamps(t);
  EXPECT_GT(rev.time_s.front(), rev.time_s.back());
  EXPECT_NEAR(rev.omega_rad_s[15], -0.05, 1e-12);  // derived from the reversed clock
  EXPECT_NEAR(WithoutVelocity(t).omega_rad_s[15], 0.05, 1e-12);
  const auto rows = ReversedRows(t);
  EXPECT_EQ(rows.beta_rad.front(), t.beta_rad.back());
  EXPECT_EQ(DuplicateRows(t, 10).beta_rad.size(), 33u);
}

TEST(Synthetic, WrongPhysicsShapes) {
  Scene s;
  const double Mmax = Plateau();
  const auto coulomb = WrongPhysicsScene(Physics::kCoulombStep, s, 100);
  EXPECT_EQ(coulomb.torque_Nm[0], 0);
  EXPECT_EQ(coulomb.torque_Nm[1], Mmax);
  const auto saw = WrongPhysicsScene(Physics::kStickSlip, s, 3001);
  int drops = 0;
  for (std::size_t i = 1; i < saw.beta_rad.size(); ++i) drops += saw.torque_Nm[i] < saw.torque_Nm[i - 1] - 0.3 * Mmax;
  // The first rise and the first five teeth end in a drop to 0.6 M_max; the sixth tooth ends at
  // the last point (a drop there or not, by rounding).
  EXPECT_GE(drops, 6);
  EXPECT_LE(drops, 7);
  const auto bil = WrongPhysicsScene(Physics::kBilinear, s, 100);
  EXPECT_DOUBLE_EQ(bil.torque_Nm.back(), Mmax);
  const auto hard = WrongPhysicsScene(Physics::kHardening, s, 100);
  EXPECT_NEAR(hard.torque_Nm.back(), 1.5 * Mmax, 0.001 * Mmax);  // f(3) is within 0.1 % of the plateau
  const auto creep = WrongPhysicsScene(Physics::kCreepStep, s, 100);
  EXPECT_DOUBLE_EQ(creep.torque_Nm.front(), 0.6 * Mmax);
  EXPECT_EQ(creep.beta_rad.front(), 0);
  EXPECT_NEAR(creep.beta_rad.back(), TwistScale() * (1 - std::exp(-5.0)), 1e-15);
  const auto noise = WrongPhysicsScene(Physics::kPureNoise, s, 100);
  EXPECT_EQ(noise.torque_Nm[50], 0);
}

}  // namespace
}  // namespace twistfit::testing
