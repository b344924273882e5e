// Protects the model against the seed paper's errata (../shared/docs/model.md, "Errata of the
// seed"): the product's functions (the `series` evaluator, TwistMoment and its gradient, the
// Hertz relations) are checked against the corrected equations, and the printed ones are shown
// to disagree with them, in double precision. Seed: ../shared/seed/000_ad547cdd62af757c.txt. Notation: kp = c/a, f = M_e/(mu P a),
// x = G a^2 beta/(mu P), s = (1 - 3 f/2)^(1/2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "twistfit/model/hertz.h"
#include "twistfit/model/master_curve.h"
#include "twistfit/model/torsion.h"

namespace twistfit::model {
namespace {

// --- the seed's equations, as printed (the errata) and as corrected ---------------------------
// The corrected ones are what the product must satisfy; every test below evaluates the product
// (EvaluateMaster, TwistMoment and its gradient) and checks it against them, and checks that the
// printed ones disagree with it.

// Eq. 14 as printed: f = 2/3 [1 - 1/6 (1 + 3 (a/c)^2)^2].
double Eq14Printed(double kp) {
  const double t = 1 + 3 / (kp * kp);
  return 2.0 / 3 * (1 - t * t / 6);
}
// Eq. 14 corrected (the inverse of Eq. 15): f = 2/3 [1 - 1/16 (1 + 3 (c/a)^2)^2].
double Eq14Corrected(double kp) {
  const double t = 1 + 3 * kp * kp;
  return 2.0 / 3 * (1 - t * t / 16);
}
// Eq. 15: c/a = 3^(-1/2) (4 (1 - 3f/2)^(1/2) - 1)^(1/2).
double Eq15(double f) { return std::sqrt((4 * std::sqrt(1 - 1.5 * f) - 1) / 3); }
// Eq. 16 (correct as printed): x = 3/128 (1 - kp^2)(11 - 3 kp^2).
double Eq16(double kp) { return 3.0 / 128 * (1 - kp * kp) * (11 - 3 * kp * kp); }
// Eq. 17 as printed: x = 1/8 [1 - s][3 - s^2].
double Eq17Printed(double f) {
  const double s = std::sqrt(1 - 1.5 * f);
  return (1 - s) * (3 - s * s) / 8;
}
// Eq. 17 corrected (Eq. 15 into Eq. 16): x = 1/8 (1 - s)(3 - s).
double Eq17Corrected(double f) {
  const double s = std::sqrt(1 - 1.5 * f);
  return (1 - s) * (3 - s) / 8;
}
// Eq. 17 printed, solved for f by bisection on s in [0, 1] (x decreases in s): what a fit built
// on the printed equation would use.
double F17Printed(double x) {
  double lo = 0, hi = 1;
  for (int i = 0; i < 200; ++i) {
    const double s = (lo + hi) / 2;
    ((1 - s) * (3 - s * s) / 8 > x ? lo : hi) = s;
  }
  const double s = (lo + hi) / 2;
  return 2.0 / 3 * (1 - s * s);
}

MasterPoint Series(double x) { return EvaluateMaster(Evaluator::kSeries, x); }
double ExactF(double x) { return EvaluateMaster(Evaluator::kExact, x).f; }

// A few roundings of sqrt and products on numbers of order one.
constexpr double kSeriesRoundoff = 8 * 2.220446049250313e-16;

// --- Eqs. 14-17: the product's two-term series is the corrected relation ----------------------

TEST(Errata, SeriesEvaluatorSatisfiesCorrectedEqs14To17) {
  for (double x = 0.005; x <= kSeriesValidMaxX; x += 0.005) {
    const MasterPoint p = Series(x);
    ASSERT_TRUE(p.valid) << x;
    EXPECT_NEAR(p.f, Eq14Corrected(p.kp), kSeriesRoundoff) << "Eq. 14 at x = " << x;
    // Eq. 15 compared in kp^2: near x = 33/128 (kp -> 0) the square root amplifies rounding.
    EXPECT_NEAR(Eq15(p.f) * Eq15(p.f), p.kp * p.kp, kSeriesRoundoff) << "Eq. 15 at x = " << x;
    EXPECT_NEAR(Eq16(p.kp), x, kSeriesRoundoff) << "Eq. 16 at x = " << x;
    EXPECT_NEAR(Eq17Corrected(p.f), x, kSeriesRoundoff) << "Eq. 17 at x = " << x;
    // The printed Eq. 14 is negative for every stick ratio (no moment at all), and the printed
    // Eq. 17 does not give back the twist.
    EXPECT_LT(Eq14Printed(p.kp), 0.0) << x;
    EXPECT_GT(std::fabs(Eq17Printed(p.f) - x), 1e-3 * x) << x;
  }
  // At full stick (x = 0, c = a) the product's moment vanishes; the printed Eq. 14 gives
  // 2/3 (1 - 16/6) = -10/9.
  EXPECT_EQ(Series(0).f, 0.0);
  EXPECT_EQ(Series(0).kp, 1.0);
  EXPECT_EQ(ExactF(0), 0.0);
  EXPECT_NEAR(Eq14Printed(1.0), -10.0 / 9, 1e-15);
}

// err(x) = O(x^p) <=> err(2x)/err(x) -> 2^p. A second-order-correct relation has error O(x^3).
constexpr double kOrder3Ratio = 8, kOrder2Ratio = 4;
constexpr double kRatioTol = 0.06;  // the next order shifts the ratio by 0.04-0.05 at x = 5e-4, halving per step
constexpr double kOrderMaxX = 5e-4;  // largest x of the halving sequence (2x = 1e-3)
constexpr double kOrderMinX = 3e-5;

TEST(Errata, SeriesIsSecondOrderAgainstTheExactCurvePrintedEq17OnlyFirst) {
  // Both errors against the product's exact evaluator (<= 0.5 ulp, test_master_accuracy).
  const auto err_c = [](double x) { return Series(x).f - ExactF(x); };
  const auto err_p = [](double x) { return F17Printed(x) - ExactF(x); };
  for (double x = kOrderMaxX; x >= kOrderMinX; x /= 2) {
    const double rc = err_c(2 * x) / err_c(x), rp = err_p(2 * x) / err_p(x);
    std::printf("Eq.17: x = %-8.3g series err = %-11.4g ratio %.4f | printed err = %-11.4g ratio %.4f\n",
                x, err_c(x), rc, err_p(x), rp);
    EXPECT_NEAR(rc, kOrder3Ratio, kRatioTol) << "x = " << x;
    EXPECT_NEAR(rp, kOrder2Ratio, kRatioTol) << "x = " << x;
  }
  // Both have the full-stick slope f ~ 16 x/3 of the exact curve.
  EXPECT_NEAR(Series(1e-8).f / 1e-8, 16.0 / 3, 1e-6);
  EXPECT_NEAR(F17Printed(1e-8) / 1e-8, 16.0 / 3, 1e-6);
}

// --- Eqs. 18, 35, 37: stiffness and the viscous moment ------------------------------------------

// Figure 3 of the seed (../shared/docs/model.md), with a faster twist so the viscous term is
// visible.
struct Fig3 {
  double G = 3.42e6, eta = 6658, mu = 0.27, P = 20.05, a = 5.0e-3, omega = 1.0;
  Params params() const { return {mu, G, eta, a}; }
};

Moment ProductMoment(const Fig3& p, double beta, MomentGradient* grad = nullptr) {
  return TwistMoment(p.params(), p.P, beta, p.omega, Evaluator::kSeries, grad);
}
// w = 1 - 3 M_e/(2 mu P a), from the product's elastic moment.
double W(const Fig3& p, double beta) {
  return 1 - 1.5 * ProductMoment(p, beta).elastic / (p.mu * p.P * p.a);
}
// Eq. 18: S_e = dM_e/dbeta = 16 a^3 G / (3 [2 w^(-1/2) - 1]).
double SeEq18(const Fig3& p, double beta) {
  return 16 * p.a * p.a * p.a * p.G / (3 * (2 / std::sqrt(W(p, beta)) - 1));
}
// Eq. 35's viscous term: 16 a^3 eta omega / (3 [2 w^(-1/2) - 1]).
double MvEq35(const Fig3& p, double beta) {
  return 16 * p.a * p.a * p.a * p.eta * p.omega / (3 * (2 / std::sqrt(W(p, beta)) - 1));
}
// Eq. 37 with the factor w^e: e = 1 as printed, e = -3/2 corrected.
double SEq37(const Fig3& p, double beta, double e) {
  const double se = SeEq18(p, beta);
  const double a4 = p.a * p.a * p.a * p.a;
  return se * (1 - 9 * p.eta * p.omega / (32 * p.mu * p.G * p.G * p.P * a4) * std::pow(W(p, beta), e) * se * se);
}
// The product's apparent stiffness dM/dbeta from its analytic gradient: M depends on G and
// beta only through x = G a^2 beta/(mu P), so dM/dbeta = (G/beta) dM/dG.
double ProductStiffness(const Fig3& p, double beta) {
  MomentGradient g;
  ProductMoment(p, beta, &g);
  return p.G / beta * g.d_G;
}

// dM/dbeta of the product's moment by Richardson extrapolation of central differences
// (h, h/2, h/4: error O(h^6)).
double Derivative(const Fig3& p, double beta, double h) {
  const auto M = [&](double b) { return ProductMoment(p, b).total; };
  const auto d = [&](double hh) { return (M(beta + hh) - M(beta - hh)) / (2 * hh); };
  const double d1 = d(h), d2 = d(h / 2), d4 = d(h / 4);
  const double r1 = (4 * d2 - d1) / 3, r2 = (4 * d4 - d2) / 3;
  return (16 * r2 - r1) / 15;
}

constexpr double kDerivativeRelTol = 1e-9;   // Richardson's own accuracy here is ~1e-11
constexpr double kPrintedMinRelError = 1e-3;  // the printed factor is off by more than this

TEST(Errata, ProductMomentIsEq35AndItsStiffnessTheCorrectedEq37) {
  const Fig3 p;
  const double beta0 = p.mu * p.P / (p.G * p.a * p.a);  // twist scale, x = beta/beta0
  double worst_c = 0, best_p = 1e300;
  for (double x = 0.02; x <= 0.25; x += 0.01) {
    const double beta = x * beta0;
    const Moment m = ProductMoment(p, beta);
    EXPECT_NEAR(m.stiffness, SeEq18(p, beta), 1e-13 * m.stiffness) << "Eq. 18 at x = " << x;
    EXPECT_NEAR(m.viscous, MvEq35(p, beta), 1e-13 * m.viscous) << "Eq. 35 at x = " << x;
    const double s = ProductStiffness(p, beta);
    const double num = Derivative(p, beta, 1e-2 * beta0);
    EXPECT_NEAR(s / num, 1.0, kDerivativeRelTol) << "analytic vs numerical dM/dbeta at x = " << x;
    const double rc = std::fabs(SEq37(p, beta, -1.5) / s - 1);
    const double rp = std::fabs(SEq37(p, beta, 1.0) / s - 1);
    worst_c = std::max(worst_c, rc);
    best_p = std::min(best_p, rp);
    EXPECT_LT(rc, kDerivativeRelTol) << "corrected Eq. 37 at x = " << x;
    EXPECT_GT(rp, kPrintedMinRelError) << "printed Eq. 37 at x = " << x;
  }
  std::printf("Eq.37 vs the product's dM/dbeta: corrected worst %.3g relative, printed best %.3g relative\n",
              worst_c, best_p);
  // Without viscosity both reduce to the elastic stiffness of Eq. 18.
  Fig3 q;
  q.omega = 0;
  EXPECT_DOUBLE_EQ(SEq37(q, 0.1 * beta0, 1.0), SEq37(q, 0.1 * beta0, -1.5));
  EXPECT_NEAR(SEq37(q, 0.1 * beta0, -1.5) / ProductStiffness(q, 0.1 * beta0), 1.0, 1e-13);
}

// --- Eqs. 1, 2, 4: Hertz -------------------------------------------------------------------------

constexpr double kHertzRelTol = 4 * 2.220446049250313e-16;  // a few roundings of cbrt and products

TEST(Errata, Eq2ExponentIsOneThirdConsistentWithEq4) {
  const double P = 20.05, R = 0.04, Estar = 6e6;
  const double a = ContactRadius(P, R, Estar);
  // Eq. 4 as printed (it is right): delta = (9 P^2/(16 R E*^2))^(1/3) = a^2/R with a from Eq. 2
  // only if Eq. 2 has the exponent 1/3.
  const double delta_eq4 = std::cbrt(9 * P * P / (16 * R * Estar * Estar));
  EXPECT_NEAR(a * a / R / delta_eq4, 1.0, kHertzRelTol);
  EXPECT_NEAR(Approach(P, R, Estar) / delta_eq4, 1.0, kHertzRelTol);
  EXPECT_NEAR(a, std::cbrt(3 * P * R / (4 * Estar)), kHertzRelTol * a);
  // The printed exponent 1/2 contradicts Eq. 4 (and is not even a length: (N m/Pa)^(1/2) = m^1.5).
  const double a_printed = std::sqrt(3 * P * R / (4 * Estar));
  EXPECT_GT(std::fabs(a_printed * a_printed / R / delta_eq4 - 1), 0.5);
  // Scaling: a ~ P^(1/3), so 8 P doubles the radius.
  EXPECT_NEAR(ContactRadius(8 * P, R, Estar) / a, 2.0, kHertzRelTol);
}

TEST(Errata, Eq1PressureIsThePeakNotTheMean) {
  // p(r) = p0 sqrt(1 - r^2/a^2) integrates to 2 pi a^2 p0/3 = P only for p0 = 3P/(2 pi a^2).
  const double P = 19.32, a = 5.6e-3;
  const double p0 = PeakPressure(P, a);
  EXPECT_NEAR(2 * std::numbers::pi * a * a * p0 / 3 / P, 1.0, kHertzRelTol);
  EXPECT_NEAR(p0 / MeanPressure(P, a), 1.5, kHertzRelTol);
}

}  // namespace
}  // namespace twistfit::model
