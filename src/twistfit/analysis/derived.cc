#include "twistfit/analysis/derived.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "twistfit/model/torsion.h"

namespace twistfit::analysis {

namespace {

// One quantity as a function of the whole engine parameter vector.
struct Quantity {
  int which;  // 0 torque_max, 1 stiffness0, 2 time_constant
  int i_mu, i_G, i_eta, i_a;
  double P;
  const std::optional<HertzTie>* hertz;
  double operator()(const std::vector<double>& th) const {
    const double mu = th[i_mu], G = th[i_G], eta = th[i_eta];
    const double a = *hertz ? HertzRadius(**hertz, P, G) : th[i_a];
    switch (which) {
      case 0: return model::FullSlipTorque(mu, P, a);
      case 1: return model::InitialStiffness(G, a);
      default: return eta / G;
    }
  }
};

// The fitted parameter vector, Problem order.
std::vector<double> Values(const fit::FitResult& core) {
  std::vector<double> theta(core.parameters.size());
  for (std::size_t j = 0; j < theta.size(); ++j) theta[j] = core.parameters[j].value;
  return theta;
}

DerivedQuantity Derive(const fit::FitResult& core, const Quantity& f) {
  DerivedQuantity q;
  const int npar = static_cast<int>(core.parameters.size());
  const std::vector<double> theta = Values(core);
  q.value = f(theta);
  const bool have_cov = static_cast<int>(core.covariance.size()) == npar * npar;
  if (!have_cov || (!core.usable() && core.status != fit::FitStatus::kNotIdentifiable)) {
    q.note = "no covariance: " + core.message;
    return q;
  }
  std::vector<double> grad(npar, 0.0);
  int at_bound = -1;
  for (int j = 0; j < npar; ++j) {
    if (core.parameters[j].status == fit::ParameterStatus::kFixed) continue;
    auto hi = theta, lo = theta;
    const double h = 1e-6 * std::fabs(theta[j]);
    hi[j] += h, lo[j] -= h;
    grad[j] = (f(hi) - f(lo)) / (2 * h);
    if (grad[j] != 0 && core.parameters[j].status == fit::ParameterStatus::kAtBound) at_bound = j;
  }
  if (at_bound >= 0) {
    // Its covariance row is zero, so a delta-method interval would ignore the uncertainty that
    // matters most. Map that parameter's own (one-sided) interval through the quantity instead,
    // the other parameters at their estimates.
    const auto& pb = core.parameters[at_bound];
    if (pb.ci) {
      auto lo = theta, hi = theta;
      lo[at_bound] = pb.ci->lower, hi[at_bound] = pb.ci->upper;
      const double a = f(lo), b = f(hi);
      q.ci = fit::Interval{std::min(a, b), std::max(a, b), true};
      q.note = pb.name + " is at its bound: interval mapped from its one-sided interval, the other parameters at their estimates";
    } else {
      q.note = "depends on " + pb.name + ", which is at its bound and has no interval";
    }
    return q;
  }
  double var = 0;
  for (int i = 0; i < npar; ++i)
    for (int j = 0; j < npar; ++j) var += grad[i] * core.covariance[i * npar + j] * grad[j];
  if (!(var > 0 && std::isfinite(var))) {
    q.note = "not determined by the data (zero variance direction)";
    return q;
  }
  q.standard_error = std::sqrt(var);
  if (core.t_quantile <= 0) {  // no degrees of freedom left: a standard error, no interval
    q.note = "no degrees of freedom for an interval";
    return q;
  }
  // Delta method, symmetric: eta enters the model linearly, so tau = eta/G is close to normal
  // even when poorly determined (a log-scale interval under-covered there: coverage study).
  const double t = core.t_quantile;
  q.ci = fit::Interval{q.value - t * *q.standard_error, q.value + t * *q.standard_error, false};
  if (q.ci->lower < 0) {
    q.ci->lower = 0;
    q.ci->one_sided = true;
    q.note = "lower end cut at 0 (the quantity is positive)";
  }
  return q;
}

}  // namespace

bool HasPerTestParameters(const Layout& layout) {
  for (const auto& per_test : layout.index)
    for (const int i : per_test)
      if (i != per_test.front()) return true;
  return false;
}

DerivedSet DeriveQuantities(const fit::FitResult& core, const Layout& layout, int test, double P,
                            const std::optional<HertzTie>& hertz, bool elastic) {
  const auto& ix = layout.index;
  Quantity f{0, ix[0][test], ix[1][test], ix[2][test], ix[3][test], P, &hertz};
  DerivedSet out;
  out.torque_max = Derive(core, f);
  f.which = 1;
  out.stiffness0 = Derive(core, f);
  f.which = 2;
  if (elastic) {
    out.time_constant.value = f(Values(core));
    out.time_constant.note = "elastic model: eta = 0";
  } else {
    out.time_constant = Derive(core, f);
  }
  return out;
}

}  // namespace twistfit::analysis
