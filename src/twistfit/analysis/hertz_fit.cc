// Hertz under a fit (contract: hertz_fit.h).
#include "twistfit/analysis/hertz_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "twistfit/analysis/derived.h"
#include "twistfit/analysis/parameters.h"
#include "twistfit/analysis/torsion_problem.h"
#include "twistfit/common/format.h"

namespace twistfit::analysis {
namespace {

// The exponent of l with which a base parameter moves along the family (mu l, G l^3, eta l^3);
// 0 for the others (nuisance parameters do not move).
int FamilyExponent(std::string_view base) { return base == "mu" ? 1 : base == "G" || base == "eta" ? 3 : 0; }

// The range of l > 0 that keeps every moving parameter within its bounds (the user's or the
// physical defaults), as [lo, hi]; l = 1 is the fit.
std::pair<double, double> FamilyRange(const TorsionFitOptions& o, const fit::FitResult& c) {
  double lo = 0, hi = std::numeric_limits<double>::infinity();
  for (const auto& p : c.parameters) {
    const std::string_view base = BaseName(p.name);
    const int k = FamilyExponent(base);
    if (k == 0 || !(p.value > 0)) continue;
    const ParameterInfo& info = *BaseParameterOf(base);
    const Bounds d = info.bounds;
    const ParameterSetting& s = SettingOf(o, info.id);
    const double blo = s.lower.value_or(d.lower), bhi = s.upper.value_or(d.upper);
    lo = std::max(lo, std::pow(blo / p.value, 1.0 / k));
    hi = std::min(hi, std::pow(bhi / p.value, 1.0 / k));
  }
  return {lo, hi};
}

// Correlation of the parameters named a and b from the fit's covariance, NaN when either has no
// covariance row (fixed, at a bound, or in a null direction the engine found).
double Correlation(const fit::FitResult& c, const std::string& a, const std::string& b) {
  const std::size_t n = c.parameters.size();
  if (c.covariance.size() != n * n) return std::numeric_limits<double>::quiet_NaN();
  std::size_t i = n, j = n;
  for (std::size_t k = 0; k < n; ++k) {
    if (c.parameters[k].name == a) i = k;
    if (c.parameters[k].name == b) j = k;
  }
  if (i == n || j == n) return std::numeric_limits<double>::quiet_NaN();
  const double cii = c.covariance[i * n + i], cjj = c.covariance[j * n + j];
  if (!(cii > 0 && cjj > 0)) return std::numeric_limits<double>::quiet_NaN();
  return c.covariance[i * n + j] / std::sqrt(cii * cjj);
}

double MeanP(const std::vector<TestSeries>& branches, std::vector<double>* all = nullptr) {
  double sum = 0;
  std::size_t n = 0;
  for (const auto& b : branches)
    for (const double P : b.P) {
      sum += P, ++n;
      if (all) all->push_back(P);
    }
  return n > 0 ? sum / static_cast<double>(n) : 0;
}

// The fit with G held at its estimate: the covariance of the other estimated parameters,
// c s^2 (J^T J)^-1 over them (the engine's formula, least_squares.h), J at the solution. Holding
// G picks one point of the family; the combinations that do not move along it (mu G^(-1/3),
// eta/G) have the same variance at every point, so the derived quantities' intervals come from
// this conditional covariance (the engine's own has no rows for parameters in a null direction).
// nullopt when the evaluation or the inverse fails.
std::optional<fit::FitResult> HeldAtG(const TorsionFitOptions& o, const std::vector<TestSeries>& branches,
                                      const Layout& layout, model::Evaluator ev, const fit::FitResult& core) {
  const std::size_t p = core.parameters.size(), n = static_cast<std::size_t>(core.n);
  fit::FitResult held = core;
  std::vector<std::size_t> free;
  for (std::size_t j = 0; j < p; ++j) {
    auto& q = held.parameters[j];
    if (BaseName(q.name) == "G") q.status = fit::ParameterStatus::kFixed;
    if (q.status == fit::ParameterStatus::kFree || q.status == fit::ParameterStatus::kPrior) free.push_back(j);
  }
  std::vector<double> th(p), r(n), J(n * p);
  for (std::size_t j = 0; j < p; ++j) th[j] = core.parameters[j].value;
  const Evaluation eval{&branches, &layout, o.hertz, ev};
  if (free.empty() || n == 0 || !eval.Eval(th.data(), r.data(), J.data(), n)) return std::nullopt;
  // (J_F^T J_F)^-1 = D (D J_F^T J_F D)^-1 D with D = diag(1/||J_j||): the equilibrated normal
  // matrix (unit diagonal, a handful of columns) by LDL^T; none when a column vanishes or the
  // matrix is numerically singular. (Eigen's JacobiSVD here cost 16 s of compile time a build.)
  const std::size_t m = free.size();
  Eigen::MatrixXd Jf(n, m);
  for (std::size_t a = 0; a < m; ++a) Jf.col(Eigen::Index(a)) = Eigen::Map<const Eigen::VectorXd>(J.data() + free[a] * n, Eigen::Index(n));
  const Eigen::VectorXd norm = Jf.colwise().norm().transpose();
  if (!(norm.minCoeff() > 0)) return std::nullopt;
  const Eigen::VectorXd d = norm.cwiseInverse();
  const Eigen::MatrixXd A = d.asDiagonal() * (Jf.transpose() * Jf) * d.asDiagonal();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-14 * ldlt.vectorD().maxCoeff())) return std::nullopt;
  const Eigen::MatrixXd inv = d.asDiagonal() * ldlt.solve(Eigen::MatrixXd::Identity(Eigen::Index(m), Eigen::Index(m))) * d.asDiagonal();
  const double scale = core.residual_diagnostics.covariance_inflation * core.s2;
  held.covariance.assign(p * p, 0.0);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = 0; b < m; ++b) held.covariance[free[a] * p + free[b]] = scale * inv(Eigen::Index(a), Eigen::Index(b));
  held.status = fit::FitStatus::kOk;
  return held;
}

// E* from G: mu and G confounded (hertz_fit.h).
void JudgeConfounded(const TorsionFitOptions& o, const std::vector<TestSeries>& branches, const Layout& layout,
                     TorsionFitResult& out) {
  const HertzTie& h = *o.hertz;
  fit::FitResult& c = out.core;
  const bool viscous = out.model_name == "viscoelastic";
  // A held mu, G or (viscoelastic) eta fixes l: then Hertz does determine the rest.
  if (o.mu.fixed || o.G.fixed || (viscous && o.eta.fixed)) return;
  const double P = MeanP(branches);
  double mu = 0, G = 0;
  for (const auto& p : c.parameters) {
    if (p.name == "mu" || (mu == 0 && BaseName(p.name) == "mu")) mu = p.value;
    if (p.name == "G" || (G == 0 && BaseName(p.name) == "G")) G = p.value;
  }
  const auto [lo, hi] = FamilyRange(o, c);
  // torque_max and time_constant do not move along the family: their intervals from the fit
  // held at G (each test's own ones too).
  if (c.status == fit::FitStatus::kOk || c.status == fit::FitStatus::kNotIdentifiable) {
    if (const auto held = HeldAtG(o, branches, layout, out.evaluator, c)) {
      const bool elastic = out.model_name == "elastic";
      const DerivedSet d = DeriveQuantities(*held, layout, 0, P, o.hertz, elastic);
      out.torque_max = d.torque_max, out.time_constant = d.time_constant;
      for (auto& t : out.derived_per_test) {
        const DerivedSet e = DeriveQuantities(*held, layout, t.test, MeanP(std::vector<TestSeries>(1, branches[static_cast<std::size_t>(t.test)])), o.hertz, elastic);
        t.torque_max = e.torque_max, t.time_constant = e.time_constant;
      }
    }
  }
  const std::string note =
      "not determined: with E* from G (--hertz nu=) the curve depends on mu and G only through mu G^(-1/3) "
      "and eta/G; the value is one point of the family (mu l, G l^3, eta l^3)";
  for (auto& p : c.parameters) {
    const int k = FamilyExponent(BaseName(p.name));
    if (k == 0 || p.status == fit::ParameterStatus::kFixed) continue;
    p.standard_error.reset();
    p.ci.reset();
    p.ci_method = fit::IntervalKind::kNone;
    p.note = note;
    if (lo <= hi) out.ranges.push_back({p.name, p.value * std::pow(lo, k), p.value * std::pow(hi, k)});
  }
  const double S0 = 2 * P * h.R * (1 - h.nu);  // 16 G a^3/3 with a^3 = 3 P R (1 - nu)/(8 G)
  out.stiffness0.standard_error.reset();
  out.stiffness0.ci.reset();
  out.stiffness0.note = "fixed by the Hertz tie (2 P R (1 - nu)), not fitted";

  std::string w = "mu and G are confounded: with E* from the pair's G (--hertz nu=" + FormatHuman(h.nu) +
                  ") a = (3 P R (1 - nu)/(8 G))^(1/3) scales as G^(-1/3), so the torque depends on them only through "
                  "mu G^(-1/3) = " + FormatHuman(mu / std::cbrt(G)) + " Pa^(-1/3) (and eta/G): (mu l, G l^3, eta l^3) gives the "
                  "same curve for every l";
  for (const auto& rg : out.ranges)
    if (rg.name == "mu" || rg.name == "G")
      w += (rg.name == "mu" ? "; within the bounds mu from " : ", G from ") + FormatHuman(rg.lo) + " to " + FormatHuman(rg.hi) +
           (rg.name == "G" ? " Pa" : "");
  if (const double r = Correlation(c, "mu", "G"); std::isfinite(r))
    w += "; correlation of mu and G " + FormatHuman(std::round(r * 1e4) / 1e4);
  // The engine sees the family as a near-null direction of the scaled Jacobian unless a bound
  // holds one of its parameters (then the bound, not the data, picks the point on the family).
  if (const auto& nd = c.identifiability.null_directions; !nd.empty()) {
    w += "; the scaled Jacobian has a near-null direction (relative singular value " + FormatHuman(nd[0].singular_value) + ", in";
    for (const auto& n : nd[0].names) w += " " + n;
    w += ")";
  }
  for (const auto& p : c.parameters)
    if (p.status == fit::ParameterStatus::kAtBound && FamilyExponent(BaseName(p.name)) > 0)
      w += "; " + p.name + " sits at its bound " + FormatHuman(p.value) + ", which stops the solver on the family (the bound, "
           "not the data, picks the point)";
  w += ". The initial stiffness is not fitted: the tie fixes 16 G a^3/3 = 2 P R (1 - nu) = " + FormatHuman(S0) +
       " N.m/rad at the mean P whatever G";
  if (out.lack_of_fit.misfit) w += " (the misfit suggests the data's own stiffness differs: check R and nu)";
  w += ". Only torque_max and time_constant are determined. To separate mu and G give the contact radius "
       "(--a 5.6mm --a-sd 0.3mm, e.g. from the contact print) or E* from an independent compression test "
       "(--hertz R=..,Estar=5MPa); a test reaching full slip does not (its plateau gives mu a only)";
  out.warnings.push_back(w);
  if (out.status == TorsionStatus::kOk || out.status == TorsionStatus::kAtBound) out.status = TorsionStatus::kNotIdentifiable;
}

}  // namespace

DerivedQuantity HertzContactRadius(const HertzTie& h, std::span<const double> P, double t_quantile) {
  DerivedQuantity q;
  const std::size_t n = P.size();
  if (n == 0 || !(h.Estar > 0)) return q;
  double mean = 0, ss = 0;
  for (const double p : P) mean += p / static_cast<double>(n);
  for (const double p : P) ss += (p - mean) * (p - mean);
  q.value = HertzRadius(h, mean, 0);
  const double se_P = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1) / static_cast<double>(n)) : 0;
  const std::string exact = "R and E* treated as exact (fit takes no R_sd or Estar_sd; for an uncertain radius give "
                            "--a with --a-sd)";
  if (!(se_P > 0) || !(t_quantile > 0)) {
    q.note = "a = (3 P R/(4 E*))^(1/3) at P " + FormatHuman(mean) + " N; P, " + exact + ": no interval";
    return q;
  }
  const double se = q.value * se_P / (3 * mean);  // da/dP = a/(3 P)
  q.standard_error = se;
  q.ci = fit::Interval{std::max(0.0, q.value - t_quantile * se), q.value + t_quantile * se, false};
  q.note = "a = (3 P R/(4 E*))^(1/3) at the mean P " + FormatHuman(mean) + " N; interval from P's standard error (" +
           FormatHuman(se_P) + " N over " + std::to_string(n) + " points), " + exact;
  return q;
}

void JudgeHertz(const TorsionFitOptions& o, const std::vector<TestSeries>& branches, const Layout& layout,
                TorsionFitResult& out) {
  if (!o.hertz || out.core.parameters.empty()) return;
  if (o.hertz->Estar > 0) {
    std::vector<double> all;
    MeanP(branches, &all);
    out.hertz_a = HertzContactRadius(*o.hertz, all, out.core.t_quantile);
    return;
  }
  JudgeConfounded(o, branches, layout, out);
}

}  // namespace twistfit::analysis
