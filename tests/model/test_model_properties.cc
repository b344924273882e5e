// Properties every master-curve evaluator must satisfy (limits, symmetry, derivatives, the
// scaling law), and the twist-moment layer built on it: analytic gradient against central
// differences, the identifiability family, Hertz relations, the Masing rule.
// Independent references: closed-form limits from ../shared/docs/model.md (f(0) = 0, f'(0) = 16/3,
// f''(0) = -128/3, f(inf) = 3 pi/16), the seed's Eqs. 2-4, and finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "twistfit/model/hertz.h"
#include "twistfit/model/masing.h"
#include "twistfit/model/torsion.h"

namespace twistfit::model {
namespace {

constexpr double kEps = 2.220446049250313e-16;
// Central differences with step h ~ x 1e-5 have truncation ~ 1e-10 and rounding ~ 1e-11
// relative; 1e-7 leaves two orders of margin and still catches any wrong formula.
constexpr double kFdRelTol = 1e-7;

class EvaluatorProperties : public ::testing::TestWithParam<Evaluator> {};

TEST_P(EvaluatorProperties, LimitsAtFullStickAndFullSlip) {
  const Evaluator e = GetParam();
  const MasterPoint z = EvaluateMaster(e, 0.0);
  EXPECT_EQ(z.f, 0.0);
  EXPECT_NEAR(z.dfdx, 16.0 / 3, 4 * kEps * 16 / 3);
  EXPECT_NEAR(z.d2fdx2, -128.0 / 3, 1e-9 * 128 / 3);
  EXPECT_EQ(z.kp, 1.0);
  const MasterPoint inf = EvaluateMaster(e, INFINITY);
  EXPECT_EQ(inf.f, kFullSlipF);
  EXPECT_EQ(inf.dfdx, 0.0);
  EXPECT_EQ(inf.kp, 0.0);
  const MasterPoint big = EvaluateMaster(e, 1e300);
  EXPECT_EQ(big.f, kFullSlipF);
  EXPECT_EQ(big.dfdx, 0.0);
  // 3 pi/16 is reached to double precision by x ~ 3.3 (../shared/docs/model.md).
  EXPECT_NEAR(EvaluateMaster(e, 3.4).f, kFullSlipF, kEps);
}

TEST_P(EvaluatorProperties, SubnormalTwistIsLinear) {
  const Evaluator e = GetParam();
  for (const double x : {5e-324, 1e-310, 1e-300, 1e-200, 1e-20}) {
    const MasterPoint p = EvaluateMaster(e, x);
    // f = 16x/3 (1 - 4x + ...): exact to rounding for these x.
    const double expect = 16 * x / 3;
    EXPECT_NEAR(p.f, expect, std::max(4 * kEps * expect, 4.95e-324 * 4)) << "x=" << x;
    EXPECT_NEAR(p.dfdx, 16.0 / 3, 8 * kEps) << "x=" << x;
  }
}

TEST_P(EvaluatorProperties, OddInTwist) {
  const Evaluator e = GetParam();
  for (const double x : {1e-12, 0.01, 0.2, 1.0, 2.9, 5.0, 100.0}) {
    const MasterPoint p = EvaluateMaster(e, x), m = EvaluateMaster(e, -x);
    EXPECT_EQ(m.f, -p.f) << x;
    EXPECT_EQ(m.dfdx, p.dfdx) << x;
    EXPECT_EQ(m.d2fdx2, -p.d2fdx2) << x;
    EXPECT_EQ(m.kp, p.kp) << x;
  }
  EXPECT_TRUE(std::signbit(EvaluateMaster(e, -0.0).f));
  EXPECT_TRUE(std::isnan(EvaluateMaster(e, NAN).f));
}

TEST_P(EvaluatorProperties, DerivativesMatchCentralDifferences) {
  const Evaluator e = GetParam();
  for (double x = 0.01; x < 3.0; x *= 1.37) {
    const double h = 1e-5 * x;
    const MasterPoint p = EvaluateMaster(e, x);
    const double fd1 = (EvaluateMaster(e, x + h).f - EvaluateMaster(e, x - h).f) / (2 * h);
    const double fd2 = (EvaluateMaster(e, x + h).dfdx - EvaluateMaster(e, x - h).dfdx) / (2 * h);
    EXPECT_NEAR(p.dfdx, fd1, kFdRelTol * std::fabs(p.dfdx) + 1e-9 * std::fabs(p.f) / x) << "x=" << x;
    EXPECT_NEAR(p.d2fdx2, fd2, kFdRelTol * std::fabs(p.d2fdx2) + 1e-9 * p.dfdx / x) << "x=" << x;
    // f'(x) = (16/3) kp^3 on the exact curve.
    EXPECT_NEAR(p.dfdx, 16.0 / 3 * p.kp * p.kp * p.kp, 16 * kEps * p.dfdx) << "x=" << x;
  }
}

TEST_P(EvaluatorProperties, MonotoneAndConcave) {
  // exact rounds a correctly computed value once, so it is monotone; fast interpolates with an
  // error budget of 4 ulp, so near the plateau (where f changes by < 1 ulp per step) it is
  // monotone only to within that budget.
  const Evaluator e = GetParam();
  const double slack_ulp = e == Evaluator::kExact ? 0 : 4;
  MasterPoint prev = EvaluateMaster(e, 0.0);
  for (int i = 1; i <= 4000; ++i) {
    const MasterPoint p = EvaluateMaster(e, i * 1e-3);
    ASSERT_GE(p.f, prev.f - slack_ulp * kEps * prev.f) << i;
    ASSERT_LE(p.dfdx, prev.dfdx * (1 + slack_ulp * kEps)) << i;
    ASSERT_LE(p.kp, prev.kp * (1 + slack_ulp * kEps)) << i;
    ASSERT_LE(p.f, kFullSlipF);
    prev = p;
  }
}

INSTANTIATE_TEST_SUITE_P(AccurateEvaluators, EvaluatorProperties,
                         ::testing::Values(Evaluator::kExact, Evaluator::kFast),
                         [](const ::testing::TestParamInfo<Evaluator>& param_info) {
                           return std::string(EvaluatorName(param_info.param));
                         });

TEST(EvaluatorNames, RoundTrip) {
  for (const Evaluator e : {Evaluator::kExact, Evaluator::kFast, Evaluator::kLubkin, Evaluator::kSeries})
    EXPECT_EQ(ValueOf<Evaluator>(kEvaluators, EvaluatorName(e)), e);
  EXPECT_FALSE(ValueOf<Evaluator>(kEvaluators, "Exact").has_value());
}

TEST(EllipticFromComplementaryModulus, KnownValues) {
  // K(1/sqrt 2) = Gamma(1/4)^2 / (4 sqrt(pi)) and E(1/sqrt 2) = K/2 + pi/(4K) (Legendre; DLMF 19.6.E3 / 19.7.E2).
  const double K = std::pow(std::tgamma(0.25), 2) / (4 * std::sqrt(std::numbers::pi));
  EXPECT_NEAR(EllipticKFromKp(std::sqrt(0.5)), K, 4 * kEps * K);
  EXPECT_NEAR(EllipticEFromKp(std::sqrt(0.5)), K / 2 + std::numbers::pi / (4 * K), 4 * kEps * 1.35);
  EXPECT_NEAR(EllipticKFromKp(1.0), std::numbers::pi / 2, kEps * 2);
  EXPECT_EQ(EllipticEFromKp(0.0), 1.0);
  // Near full slip K ~ ln(4/kp) (DLMF 19.12.1), where K(k) from the modulus fails.
  EXPECT_NEAR(EllipticKFromKp(1e-12), std::log(4e12), 1e-20);
}

// ---- the twist moment -------------------------------------------------------------------------

const Params kFig3{0.27, 3.42e6, 6658.0, 5e-3};  // the seed's Fig. 3 (../shared/docs/model.md)
constexpr double kFig3P = 20.05;

TEST(TwistMoment, Fig3Plateau) {
  // ../shared/docs/model.md: mu P a = 0.0271 N m, plateau 15.9 mN m, twist scale 0.063 rad.
  EXPECT_NEAR(kFig3.mu * kFig3P * kFig3.a, 0.0271, 5e-5);
  EXPECT_NEAR(FullSlipTorque(kFig3.mu, kFig3P, kFig3.a), 0.0159, 5e-5);
  EXPECT_NEAR(kFig3.mu * kFig3P / (kFig3.G * kFig3.a * kFig3.a), 0.063, 5e-4);
  const Moment m = TwistMoment(kFig3, kFig3P, 1.0, 0.0);
  EXPECT_NEAR(m.elastic, FullSlipTorque(kFig3.mu, kFig3P, kFig3.a), 4 * kEps * m.elastic);
  EXPECT_NEAR(MuFromSlipTorque(FullSlipTorque(0.31, 19.32, 5.6e-3), 19.32, 5.6e-3), 0.31, 4 * kEps);
}

TEST(TwistMoment, InitialStiffnessAndViscousTerm) {
  const Moment m = TwistMoment(kFig3, kFig3P, 0.0, 0.1, Evaluator::kExact);
  EXPECT_NEAR(m.stiffness, InitialStiffness(kFig3.G, kFig3.a), 4 * kEps * m.stiffness);
  // M_v = (16/3) eta omega c^3 with c = a at zero twist.
  EXPECT_NEAR(m.viscous, 16.0 / 3 * kFig3.eta * 0.1 * std::pow(kFig3.a, 3), 8 * kEps * m.viscous);
  EXPECT_EQ(m.elastic, 0.0);
}

TEST(TwistMoment, GradientMatchesCentralDifferences) {
  for (const Evaluator e : {Evaluator::kExact, Evaluator::kFast}) {
    for (const double beta : {1e-4, 5e-3, 0.02, 0.06, 0.15}) {
      for (const double omega : {0.0, 0.2, -0.1}) {
        MomentGradient g;
        TwistMoment(kFig3, kFig3P, beta, omega, e, &g);
        double* const analytic[4] = {&g.d_mu, &g.d_G, &g.d_eta, &g.d_a};
        for (int k = 0; k < 4; ++k) {
          Params hi = kFig3, lo = kFig3;
          double* ph[4] = {&hi.mu, &hi.G, &hi.eta, &hi.a};
          double* pl[4] = {&lo.mu, &lo.G, &lo.eta, &lo.a};
          const double h = 1e-5 * *ph[k];
          *ph[k] += h;
          *pl[k] -= h;
          const double fd =
              (TwistMoment(hi, kFig3P, beta, omega, e).total - TwistMoment(lo, kFig3P, beta, omega, e).total) / (2 * h);
          const double scale = std::fabs(TwistMoment(kFig3, kFig3P, beta, omega, e).total) / *ph[k];
          EXPECT_NEAR(*analytic[k], fd, kFdRelTol * scale + 1e-7 * std::fabs(fd))
              << EvaluatorName(e) << " beta=" << beta << " omega=" << omega << " param " << k;
        }
      }
    }
  }
}

TEST(TwistMoment, IdentifiabilityFamilyGivesTheSameCurve) {
  // (mu/l, G/l^3, eta/l^3, l a) leaves M(beta) unchanged for every l (../shared/docs/model.md).
  for (const double l : {0.5, 1.7, 3.0}) {
    const Params q{kFig3.mu / l, kFig3.G / (l * l * l), kFig3.eta / (l * l * l), kFig3.a * l};
    for (const double beta : {1e-3, 0.03, 0.1, 0.5}) {
      const double m0 = TwistMoment(kFig3, kFig3P, beta, 0.1, Evaluator::kExact).total;
      const double m1 = TwistMoment(q, kFig3P, beta, 0.1, Evaluator::kExact).total;
      EXPECT_NEAR(m1, m0, 16 * kEps * m0) << "l=" << l << " beta=" << beta;
    }
  }
}

TEST(TwistMoment, ZeroLoadTransmitsNothing) {
  const Moment m = TwistMoment(kFig3, 0.0, 0.1, 0.1);
  EXPECT_EQ(m.total, 0.0);
  EXPECT_EQ(m.stiffness, 0.0);
}

// ---- Hertz ------------------------------------------------------------------------------------

TEST(Hertz, CorrectedEq2IsConsistentWithEq4) {
  const double P = 20, R = 0.035, Es = 2 * 3.4e6 * 1.3 / (1 - 0.09);
  const double a = ContactRadius(P, R, Es);
  // Eq. 4: delta = (9 P^2/(16 R E*^2))^(1/3) must equal a^2/R with a from Eq. 2 (exponent 1/3).
  EXPECT_NEAR(Approach(P, R, Es), std::cbrt(9 * P * P / (16 * R * Es * Es)), 8 * kEps * a * a / R);
  EXPECT_NEAR(a * a * a, 3 * P * R / (4 * Es), 8 * kEps * a * a * a);
  // The printed exponent 1/2 gives a dimensionally wrong radius: (m^3)^(1/2) is not a length.
  EXPECT_GT(std::fabs(std::sqrt(3 * P * R / (4 * Es)) - a), 0.5 * a);
}

TEST(Hertz, PairsAndPlates) {
  EXPECT_DOUBLE_EQ(EffectiveShearModulus(3e6, 3e6), 1.5e6);
  EXPECT_EQ(EffectiveShearModulus(3e6, INFINITY), 3e6);
  EXPECT_EQ(RelativeRadius(0.04, INFINITY), 0.04);
  EXPECT_DOUBLE_EQ(RelativeRadius(0.04, 0.04), 0.02);
  EXPECT_DOUBLE_EQ(EffectiveYoungModulus(5e6, 0.3, INFINITY, 0.3), 5e6 / 0.91);
  EXPECT_DOUBLE_EQ(PeakPressure(10, 0.01), 1.5 * MeanPressure(10, 0.01));
  EXPECT_DOUBLE_EQ(ShearModulus(2.6e6, 0.3), 1e6);
}

// ---- Masing -----------------------------------------------------------------------------------

std::vector<Moment> History(const std::vector<double>& beta, Evaluator e = Evaluator::kExact) {
  std::vector<double> omega(beta.size(), 0.0);
  std::vector<Moment> out(beta.size());
  PredictHistory(kFig3, kFig3P, beta, omega, e, out);
  return out;
}

TEST(Masing, FirstLoadingIsTheVirginCurveAndUnloadingReachesTheMirrorPoint) {
  const double A = 0.05;
  std::vector<double> beta;
  for (int i = 0; i <= 100; ++i) beta.push_back(A * i / 100);
  for (int i = 99; i >= -100; --i) beta.push_back(A * i / 100);
  const auto m = History(beta);
  const double MA = TwistMoment(kFig3, kFig3P, A, 0, Evaluator::kExact).elastic;
  EXPECT_EQ(m[100].elastic, MA);
  // M* - 2 M_load(A) = -M*: the descending branch meets the mirror point (-A, -M*).
  EXPECT_NEAR(m.back().elastic, -MA, 8 * kEps * MA);
  // Right after the reversal the contact is fully stuck again: stiffness back to 16 G a^3/3.
  EXPECT_NEAR(m[101].stiffness, InitialStiffness(kFig3.G, kFig3.a), 0.05 * InitialStiffness(kFig3.G, kFig3.a));
  // Half-way down (beta = 0) the moment is M* - 2 M_load(A/2).
  EXPECT_NEAR(m[200].elastic, MA - 2 * TwistMoment(kFig3, kFig3P, A / 2, 0, Evaluator::kExact).elastic, 8 * kEps * MA);
}

TEST(Masing, InnerLoopClosesAndRejoinsTheOuterBranch) {
  // Load to 0.06, unload to 0.03, reload to 0.08: after passing 0.06 the curve is the virgin one.
  std::vector<double> beta;
  for (int i = 0; i <= 60; ++i) beta.push_back(i * 1e-3);
  for (int i = 59; i >= 30; --i) beta.push_back(i * 1e-3);
  for (int i = 31; i <= 80; ++i) beta.push_back(i * 1e-3);
  const auto m = History(beta);
  const double virgin = TwistMoment(kFig3, kFig3P, 0.08, 0, Evaluator::kExact).elastic;
  EXPECT_EQ(m.back().elastic, virgin);
  // At 0.06 on the way up the reloading branch returns exactly to the turning point.
  const std::size_t at_turn = 61 + 30 + 29;  // index of beta = 0.060 on reloading
  EXPECT_NEAR(beta[at_turn], 0.06, 1e-15);
  EXPECT_NEAR(m[at_turn].elastic, m[60].elastic, 8 * kEps * m[60].elastic);
}

TEST(Masing, LoopEnergyFollowsTheCubeLawAtSmallAmplitude) {
  // W -> (256/9) mu P a beta0 x_A^3 as x_A -> 0 (from f''(0) = -128/3; masing.h).
  const double beta0 = kFig3.mu * kFig3P / (kFig3.G * kFig3.a * kFig3.a);
  const double scale = kFig3.mu * kFig3P * kFig3.a * beta0;
  double prev_ratio = 0;
  for (const double xa : {1e-2, 1e-3, 1e-4}) {
    const double W = LoopDissipation(kFig3, kFig3P, xa * beta0, Evaluator::kExact);
    const double ratio = W / (scale * xa * xa * xa) / (256.0 / 9);
    EXPECT_NEAR(ratio, 1.0, 20 * xa) << "x_A=" << xa;  // next term is O(x_A)
    if (prev_ratio != 0) {
      EXPECT_LT(std::fabs(ratio - 1), std::fabs(prev_ratio - 1));
    }
    prev_ratio = ratio;
  }
}

TEST(Masing, LoopEnergyMatchesTheAreaOfThePredictedLoop) {
  const double A = 0.04;
  constexpr int kSteps = 4000;
  std::vector<double> beta;
  // Virgin loading to A, then a full cycle A -> -A -> A.
  for (int i = 0; i <= kSteps; ++i) beta.push_back(A * i / kSteps);
  for (int i = 1; i <= 2 * kSteps; ++i) beta.push_back(A - A * i / kSteps);
  for (int i = 1; i <= 2 * kSteps; ++i) beta.push_back(-A + A * i / kSteps);
  const auto m = History(beta);
  double area = 0;  // closed cycle from index kSteps to the end, trapezoid rule
  for (std::size_t i = kSteps + 1; i < beta.size(); ++i)
    area += 0.5 * (m[i].elastic + m[i - 1].elastic) * (beta[i] - beta[i - 1]);
  const double W = LoopDissipation(kFig3, kFig3P, A, Evaluator::kExact);
  EXPECT_GT(W, 0);
  // The ascending branch lies above the descending one, so the cycle integral of M dbeta is +W;
  // 4000 steps per branch put the trapezoid error near 1e-8.
  EXPECT_NEAR(area, W, 1e-6 * W);
}

TEST(Masing, LoopEnergyTendsToRigidPlasticFrictionAtLargeAmplitude) {
  // Far into full slip W -> 4 M_max beta_A (a rectangle of height 2 M_max, width 2 beta_A).
  const double Mmax = FullSlipTorque(kFig3.mu, kFig3P, kFig3.a);
  for (const double A : {1.0, 10.0}) {
    const double W = LoopDissipation(kFig3, kFig3P, A, Evaluator::kExact);
    EXPECT_LT(W, 4 * Mmax * A);
    EXPECT_NEAR(W / (4 * Mmax * A), 1.0, 0.2 / A);
  }
}

}  // namespace
}  // namespace twistfit::model
