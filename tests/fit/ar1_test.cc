// Protects the AR(1) correction of the engine (least_squares.h, THE STATISTICS) with closed
// forms on one deterministic autocorrelated line fit, where the Monte-Carlo coverage tests
// cannot tell a wrong factor from sampling noise (the review's surviving mutations: n_eff =
// n (1 - rho) without / (1 + rho); variance factor 1/(1 - rho); the profile threshold without
// the factor c):
//   rho   = lag-1 autocorrelation of the OLS residuals (computed here from its definition),
//   n_eff = n (1 - rho)/(1 + rho),  c = (1 + rho)/(1 - rho) = n / n_eff,
//   se_j  = sqrt(c) * se_j(OLS),  Wald half-width = t_{floor(n_eff) - p, 0.975} se_j
//   (FitResult::interval_dof, t_quantile, t_quantile_one_sided),
//   profile interval = Wald interval (linear model), threshold c s^2 F_{1,dof'}.
// Data: y = 1 + 0.5 x + 0.2 sin(0.7 i) + 0.1 sin(2.3 i), x = 10 i/79, n = 80: rho = 0.478,
// n_eff = 28.25, dof' = 26 (python3 with these formulas); t_{26, 0.975} from mpmath.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "line_problem.h"
#include "twistfit/fit/least_squares.h"

namespace twistfit::fit {
namespace {

constexpr double kClosedForm = 1e-9;  // relative: the engine's linear fit vs the closed form
constexpr double kT26 = 2.05552943864287318672;  // mpmath: t quantile, 26 dof, p = 0.975
constexpr double kT26OneSided = 1.70561791975927276309;  // mpmath: 26 dof, p = 0.95
constexpr double kT78 = 1.99084706881169053078;  // mpmath: 78 dof, p = 0.975

struct LineData {
  std::vector<double> x, y;
};

LineData Autocorrelated() {
  LineData d;
  const int n = 80;
  for (int i = 0; i < n; ++i) {
    d.x.push_back(10.0 * i / (n - 1));
    d.y.push_back(1 + 0.5 * d.x.back() + 0.2 * std::sin(0.7 * i) + 0.1 * std::sin(2.3 * i));
  }
  return d;
}

Problem Line(const LineData& d) { return test_problems::Line(d.x, d.y); }

struct ClosedForm {
  double b, se_b, rho;
};

ClosedForm Ols(const LineData& d) {
  const std::size_t n = d.x.size();
  const double nd = static_cast<double>(n);
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += d.x[i], my += d.y[i];
  mx /= nd;
  my /= nd;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (d.x[i] - mx) * (d.x[i] - mx);
    sxy += (d.x[i] - mx) * (d.y[i] - my);
  }
  ClosedForm c;
  c.b = sxy / sxx;
  const double a = my - c.b * mx;
  std::vector<double> r(n);
  double sse = 0, rbar = 0;
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = d.y[i] - a - c.b * d.x[i];
    sse += r[i] * r[i];
    rbar += r[i];
  }
  rbar /= nd;
  double num = 0, den = 0;
  for (std::size_t i = 0; i < n; ++i) {
    den += (r[i] - rbar) * (r[i] - rbar);
    if (i > 0) num += (r[i] - rbar) * (r[i - 1] - rbar);
  }
  c.rho = num / den;
  c.se_b = std::sqrt(sse / (nd - 2) / sxx);
  return c;
}

void ExpectRel(double got, double want, const char* what) {
  EXPECT_NEAR(got, want, kClosedForm * std::abs(want)) << what;
}

TEST(Ar1, EffectiveSampleSizeVarianceFactorAndWaldWidth) {
  const LineData d = Autocorrelated();
  const ClosedForm cf = Ols(d);
  const double n = 80;
  const double n_eff = n * (1 - cf.rho) / (1 + cf.rho);
  const double c = (1 + cf.rho) / (1 - cf.rho);
  ASSERT_EQ(std::floor(n_eff) - 2, 26) << "the data no longer give dof' = 26: rho " << cf.rho;

  const FitResult r = Fit(Line(d));  // default: automatic correction (rho 0.48 > 1.96/sqrt(80))
  ASSERT_EQ(r.status, FitStatus::kOk) << r.message;
  const ResidualDiagnostics& rd = r.residual_diagnostics;
  ExpectRel(rd.lag1_autocorrelation, cf.rho, "rho");
  EXPECT_TRUE(rd.autocorrelated);
  EXPECT_EQ(rd.correction, "effective_sample_size");
  ExpectRel(rd.effective_n, n_eff, "n_eff = n (1 - rho)/(1 + rho)");
  ExpectRel(rd.covariance_inflation, c, "c = (1 + rho)/(1 - rho)");
  ExpectRel(rd.covariance_inflation, n / rd.effective_n, "c = n / n_eff");
  const ParameterResult& b = r.parameter("b");
  ExpectRel(b.value, cf.b, "b");
  ASSERT_TRUE(b.standard_error && b.ci);
  ExpectRel(*b.standard_error, std::sqrt(c) * cf.se_b, "se = sqrt(c) se_OLS");
  ExpectRel(r.covariance[3], c * cf.se_b * cf.se_b, "C_bb = c s^2 (J^T J)^-1_bb");
  ExpectRel(b.ci->upper - b.value, kT26 * std::sqrt(c) * cf.se_b, "upper half-width, t_26");
  ExpectRel(b.value - b.ci->lower, kT26 * std::sqrt(c) * cf.se_b, "lower half-width, t_26");
  // The quantiles are in the result, for callers' own intervals (derived quantities).
  EXPECT_EQ(r.interval_dof, 26);
  ExpectRel(r.t_quantile, kT26, "FitResult::t_quantile");
  ExpectRel(r.t_quantile_one_sided, kT26OneSided, "FitResult::t_quantile_one_sided");

  // Without the correction: the OLS values, n_eff = n, c = 1, t with n - 2 = 78 dof.
  FitOptions none;
  none.autocorrelation = AutocorrelationCorrection::kNone;
  const FitResult u = Fit(Line(d), none);
  ASSERT_EQ(u.status, FitStatus::kOk) << u.message;
  EXPECT_EQ(u.residual_diagnostics.correction, "none");
  EXPECT_EQ(u.residual_diagnostics.effective_n, 80);
  EXPECT_EQ(u.residual_diagnostics.covariance_inflation, 1);
  ExpectRel(*u.parameter("b").standard_error, cf.se_b, "se_OLS");
  EXPECT_EQ(u.interval_dof, 78);
  ExpectRel(u.t_quantile, kT78, "t_78");
}

TEST(Ar1, ProfileThresholdCarriesTheFactor) {
  // Linear model: the profile interval is the Wald interval, so with the correction both are
  // sqrt(c) = 1.68 times the uncorrected width; a threshold without c gives the OLS width.
  const LineData d = Autocorrelated();
  const ClosedForm cf = Ols(d);
  const double c = (1 + cf.rho) / (1 - cf.rho);
  FitOptions opt;
  opt.interval_method = IntervalMethod::kProfile;
  const FitResult p = Fit(Line(d), opt);
  ASSERT_EQ(p.status, FitStatus::kOk) << p.message;
  EXPECT_EQ(p.residual_diagnostics.correction, "effective_sample_size");
  const ParameterResult& b = p.parameter("b");
  ASSERT_EQ(b.ci_method, IntervalKind::kProfile);
  const double half = kT26 * std::sqrt(c) * cf.se_b;
  EXPECT_NEAR(b.ci->upper - b.value, half, 1e-6 * half) << "profile upper end";
  EXPECT_NEAR(b.value - b.ci->lower, half, 1e-6 * half) << "profile lower end";
}

}  // namespace
}  // namespace twistfit::fit
