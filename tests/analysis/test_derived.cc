// Protects analysis/derived.{h,cc}: the derived quantities of a torsion fit and their
// delta-method intervals, against closed forms written here from the formulas of Lubkin
// (torque_max = 3 pi mu P a/16, stiffness0 = 16 G a^3/3) and the seed's eta/G, and the
// first-order propagation se^2 = g^T C g with the gradient in closed form:
//   d torque_max = (3 pi P/16) (a dmu + mu da),   d stiffness0 = (16/3)(a^3 dG + 3 G a^2 da),
//   d tau = d eta/G - eta dG/G^2.
// Also that each test of a joint fit gets its own parameters (per-test eta, a) and its own P,
// that the interval uses FitResult::t_quantile (the fit's level and dof), and that a quantity
// through a parameter at its bound maps that parameter's one-sided interval.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "twistfit/analysis/derived.h"

namespace twistfit::analysis {
namespace {

constexpr double kPi = std::numbers::pi;

// A fit of 5 engine parameters: mu, G, eta_1, eta_2, a (eta per test), with a made-up covariance
// (symmetric positive definite; correlations between mu and a, G and eta_k).
struct Fixture {
  fit::FitResult core;
  Layout layout{2};
  Fixture() {
    const char* names[] = {"mu", "G", "eta_1", "eta_2", "a"};
    const double values[] = {0.27, 3.42e6, 6658, 9000, 5e-3};
    for (int j = 0; j < 5; ++j) {
      fit::ParameterResult p;
      p.name = names[j];
      p.value = values[j];
      core.parameters.push_back(p);
    }
    layout.index[0] = {0, 0};
    layout.index[1] = {1, 1};
    layout.index[2] = {2, 3};
    layout.index[3] = {4, 4};
    const double sd[] = {0.01, 1e5, 300, 500, 1e-4};
    const double rho[5][5] = {{1, 0, 0, 0, -0.6},
                              {0, 1, 0.5, 0.3, 0},
                              {0, 0.5, 1, 0, 0},
                              {0, 0.3, 0, 1, 0},
                              {-0.6, 0, 0, 0, 1}};
    core.covariance.resize(25);
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j) core.covariance[i * 5 + j] = rho[i][j] * sd[i] * sd[j];
    core.status = fit::FitStatus::kOk;
    core.t_quantile = 2.5;  // any value: the interval must be value -+ this times se
  }
  double C(int i, int j) const { return core.covariance[i * 5 + j]; }
};

TEST(Derived, ClosedFormsAndDeltaMethod) {
  Fixture f;
  const double P = 20.05, mu = 0.27, G = 3.42e6, a = 5e-3;
  const DerivedSet d = DeriveQuantities(f.core, f.layout, 0, P, std::nullopt, false);
  EXPECT_NEAR(d.torque_max.value, 3 * kPi * mu * P * a / 16, 1e-15);
  EXPECT_NEAR(d.stiffness0.value / (16 * G * a * a * a / 3), 1, 1e-14);
  EXPECT_NEAR(d.time_constant.value, 6658 / G, 1e-18);
  // torque_max: g = (3 pi P/16) (a, mu) on (mu, a).
  const double k = 3 * kPi * P / 16;
  const double se_T = k * std::sqrt(a * a * f.C(0, 0) + mu * mu * f.C(4, 4) + 2 * a * mu * f.C(0, 4));
  ASSERT_TRUE(d.torque_max.standard_error);
  EXPECT_NEAR(*d.torque_max.standard_error / se_T, 1, 1e-6);  // central differences, step 1e-6
  ASSERT_TRUE(d.torque_max.ci);
  EXPECT_NEAR(d.torque_max.ci->upper - d.torque_max.value, 2.5 * se_T, 1e-6 * se_T);
  EXPECT_NEAR(d.torque_max.value - d.torque_max.ci->lower, 2.5 * se_T, 1e-6 * se_T);
  // stiffness0: g = (16/3)(a^3, 3 G a^2) on (G, a).
  const double gG = 16 * a * a * a / 3, ga = 16 * G * a * a;
  const double se_K = std::sqrt(gG * gG * f.C(1, 1) + ga * ga * f.C(4, 4) + 2 * gG * ga * f.C(1, 4));
  EXPECT_NEAR(*d.stiffness0.standard_error / se_K, 1, 1e-6);
  // tau = eta_1/G: g = (1/G, -eta/G^2) on (eta_1, G).
  const double ge = 1 / G, gg = -6658 / (G * G);
  const double se_tau = std::sqrt(ge * ge * f.C(2, 2) + gg * gg * f.C(1, 1) + 2 * ge * gg * f.C(1, 2));
  EXPECT_NEAR(*d.time_constant.standard_error / se_tau, 1, 1e-6);
}

TEST(Derived, EachTestHasItsOwnParametersAndForce) {
  Fixture f;
  EXPECT_TRUE(HasPerTestParameters(f.layout));
  const DerivedSet d2 = DeriveQuantities(f.core, f.layout, 1, 30.0, std::nullopt, false);
  EXPECT_NEAR(d2.time_constant.value, 9000 / 3.42e6, 1e-18);       // eta_2, not eta_1
  EXPECT_NEAR(d2.torque_max.value, 3 * kPi * 0.27 * 30.0 * 5e-3 / 16, 1e-15);  // its own P
  const double G = 3.42e6, ge = 1 / G, gg = -9000 / (G * G);
  const double se_tau = std::sqrt(ge * ge * f.C(3, 3) + gg * gg * f.C(1, 1) + 2 * ge * gg * f.C(1, 3));
  EXPECT_NEAR(*d2.time_constant.standard_error / se_tau, 1, 1e-6);
  Layout shared(2);
  for (auto& v : shared.index) v = {0, 0};
  EXPECT_FALSE(HasPerTestParameters(shared));
}

TEST(Derived, ElasticModelHasNoTimeConstantInterval) {
  Fixture f;
  const DerivedSet d = DeriveQuantities(f.core, f.layout, 0, 20.0, std::nullopt, true);
  EXPECT_FALSE(d.time_constant.ci);
  EXPECT_NE(d.time_constant.note.find("elastic"), std::string::npos);
}

TEST(Derived, NoDegreesOfFreedomMeansNoInterval) {
  Fixture f;
  f.core.t_quantile = 0;  // interval_dof < 1 (least_squares.h)
  const DerivedSet d = DeriveQuantities(f.core, f.layout, 0, 20.0, std::nullopt, false);
  EXPECT_TRUE(d.torque_max.standard_error);
  EXPECT_FALSE(d.torque_max.ci);
}

TEST(Derived, ParameterAtBoundMapsItsOneSidedInterval) {
  Fixture f;
  auto& mu = f.core.parameters[0];
  mu.status = fit::ParameterStatus::kAtBound;
  mu.ci = fit::Interval{0.2, 0.3, true};
  for (int j = 0; j < 5; ++j) f.core.covariance[0 * 5 + j] = f.core.covariance[j * 5 + 0] = 0;
  const double P = 20.0, a = 5e-3;
  const DerivedSet d = DeriveQuantities(f.core, f.layout, 0, P, std::nullopt, false);
  ASSERT_TRUE(d.torque_max.ci);
  EXPECT_TRUE(d.torque_max.ci->one_sided);
  EXPECT_NEAR(d.torque_max.ci->lower, 3 * kPi * 0.2 * P * a / 16, 1e-15);
  EXPECT_NEAR(d.torque_max.ci->upper, 3 * kPi * 0.3 * P * a / 16, 1e-15);
  // stiffness0 does not depend on mu: an ordinary delta-method interval.
  ASSERT_TRUE(d.stiffness0.ci);
  EXPECT_FALSE(d.stiffness0.ci->one_sided);
}

}  // namespace
}  // namespace twistfit::analysis
