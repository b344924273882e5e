// Profile-likelihood and bootstrap intervals (formulas and conventions in least_squares.h).
#include <algorithm>
#include <cmath>

#include "twistfit/fit/engine.h"

namespace twistfit::fit::internal {
namespace {

// The profile of parameter j on one side (dir = +1 / -1): returns the endpoint, or nullopt with
// a reason. `target` is the allowed rise of the objective.
struct ProfileEnd {
  std::optional<double> value;
  bool at_bound = false;
  std::string reason;
  std::optional<double> stopped_at;  // a failed refit's value (ParameterResult::ProfileFailure)
};

// `slope[k]` = C_kj / C_jj: the linearised path of the other parameters along the profile
// (the conditional mean), used to warm-start each refit; zeros when unknown.
ProfileEnd ProfileSide(const Core& core, const Solution& sol, int j, int dir, double target,
                       double step0, const std::vector<double>& slope, std::string* warning) {
  ProfileEnd end;
  const ParameterSpec& ps = core.pb.parameters[j];
  std::vector<int> active;
  for (int k : sol.estimated)
    if (k != j) active.push_back(k);
  const double t0 = sol.theta[j];
  const double bound = dir > 0 ? ps.upper : ps.lower;
  const double root_target = std::sqrt(target);
  std::vector<double> warm = sol.theta;
  // h(delta) = sqrt(S(t0 + dir delta) - S_min): close to linear in delta near the optimum.
  auto h = [&](double delta, bool* ok) {
    std::vector<double> st = warm;
    st[j] = t0 + dir * delta;
    for (int k : active) {
      const ParameterSpec& pk = core.pb.parameters[k];
      st[k] = std::clamp(warm[k] + slope[k] * (st[j] - warm[j]), pk.lower, pk.upper);
    }
    SolveOutcome o = SolveOnce(core, active, st, nullptr, sol.prior_weight);
    *ok = o.ok;
    if (!o.ok) return 0.0;
    if (o.objective < sol.objective * (1 - 1e-9) && warning != nullptr && warning->empty())
      *warning = "profile of '" + ps.name + "' found a lower SSE (" + Num(o.objective) +
                 " < " + Num(sol.objective) + "): the fit may not be at the global minimum";
    warm = o.theta;
    return std::sqrt(std::max(o.objective - sol.objective, 0.0));
  };
  const double room = std::isfinite(bound) ? std::abs(bound - t0) : kInf;
  double lo = 0, hlo = 0;  // bracket: h(lo) < root_target <= h(hi)
  double delta = std::min(step0, room);
  double hi = -1, hhi = 0;
  bool ok = true;
  for (int it = 0; it < 60; ++it) {
    const double hv = h(delta, &ok);
    if (!ok) {
      end.stopped_at = t0 + dir * delta;
      end.reason = "refit failed at " + ps.name + " = " + Num(*end.stopped_at);
      return end;
    }
    if (hv >= root_target) {
      hi = delta;
      hhi = hv;
      break;
    }
    if (delta >= room) {  // the bound is inside the interval: one-sided
      end.value = bound;
      end.at_bound = true;
      return end;
    }
    // Secant extrapolation from the last two points, at least doubling the step.
    double next = hv > hlo ? delta + (root_target - hv) * (delta - lo) / (hv - hlo) : 2 * delta;
    next = std::max(next * 1.1, 2 * delta);
    lo = delta;
    hlo = hv;
    delta = std::min(next, room);
    if (delta > 1e12 * (std::abs(t0) + core.map.scale[j])) break;
  }
  if (hi < 0) {
    end.reason = "the SSE does not rise enough on this side (unbounded profile)";
    return end;
  }
  // Illinois (modified regula falsi) on h(delta) - root_target within [lo, hi].
  double flo = hlo - root_target, fhi = hhi - root_target;
  int side = 0;
  double x = hi;
  for (int it = 0; it < 50; ++it) {
    x = (lo * fhi - hi * flo) / (fhi - flo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double fx = h(x, &ok) - root_target;
    if (!ok) {
      end.stopped_at = t0 + dir * x;
      end.reason = "refit failed at " + ps.name + " = " + Num(*end.stopped_at);
      return end;
    }
    if (std::abs(fx) <= 1e-6 * root_target || (hi - lo) <= 1e-10 * (std::abs(t0) + hi)) break;
    if ((fx > 0) == (fhi > 0)) {
      hi = x;
      fhi = fx;
      if (side == -1) flo *= 0.5;
      side = -1;
    } else {
      lo = x;
      flo = fx;
      if (side == 1) fhi *= 0.5;
      side = 1;
    }
  }
  end.value = t0 + dir * x;
  return end;
}

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  // Type 7 (linear interpolation between order statistics, R's default).
  const double h = (static_cast<double>(v.size()) - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}


}  // namespace

void ProfileIntervals(const Core& core, const Solution& sol, const IntervalContext& ctx,
                      FitResult& res) {
  static_cast<void>(ctx);
  const double c = res.residual_diagnostics.covariance_inflation;
  const double t1 = res.t_quantile_one_sided, t2 = res.t_quantile;
  for (int j : sol.estimated) {
    ParameterResult& pr = res.parameters[j];
    const bool atb = sol.side[j] != BoundSide::kNone;
    const double q = atb ? t1 * t1 : t2 * t2;
    const double target = c * res.s2 * q;
    const double step = pr.standard_error ? std::sqrt(q) * *pr.standard_error
                                          : 0.1 * core.map.scale[j];
    std::vector<double> slope(core.p, 0.0);
    const std::size_t P = static_cast<std::size_t>(core.p);
    if (!res.covariance.empty() && res.covariance[j * P + j] > 0)
      for (int k = 0; k < core.p; ++k)
        slope[k] = res.covariance[k * P + j] / res.covariance[j * P + j];
    std::string warn;
    Interval iv{sol.theta[j], sol.theta[j], atb};
    bool good = true;
    for (int dir : {-1, +1}) {
      if ((dir < 0 && sol.side[j] == BoundSide::kLower) || (dir > 0 && sol.side[j] == BoundSide::kUpper))
        continue;
      ProfileEnd e =
          ProfileSide(core, sol, j, dir, target, std::max(step, 1e-300), slope, &warn);
      if (!e.value) {
        good = false;
        pr.profile_failure = ParameterResult::ProfileFailure{e.reason, e.stopped_at};
        break;
      }
      (dir < 0 ? iv.lower : iv.upper) = *e.value;
      if (e.at_bound) iv.one_sided = true;
    }
    if (!warn.empty()) res.warnings.push_back(warn);
    if (good) {
      pr.ci = iv;
      pr.ci_method = IntervalKind::kProfile;
    } else {
      res.warnings.push_back("profile interval of '" + pr.name + "' failed (" + pr.profile_failure->reason + ")" +
                             (pr.ci ? ": the Wald interval is reported" : ""));
    }
  }
}

void BootstrapIntervals(const Core& core, const Solution& sol, const IntervalContext& ctx,
                        FitResult& res) {
  const FitOptions& opt = core.opt;
  const Problem& pb = core.pb;
  ResidualDiagnostics& rd = res.residual_diagnostics;
  const double rho = rd.lag1_autocorrelation, level = res.confidence_level;
  const std::vector<bool>& in_null = ctx.in_null;
  const bool block = opt.bootstrap_kind == BootstrapKind::kBlock ||
                     (opt.bootstrap_kind == BootstrapKind::kAuto && rd.autocorrelated);
  const int n = core.n;
  int L = 1;
  if (block) {
    if (opt.block_length > 0) {
      L = opt.block_length;
    } else {
      // Carlstein (1986) for AR(1): L = (2 rho / (1 - rho^2))^(2/3) n^(1/3).
      const double rr = std::clamp(rho, 0.0, 0.99);
      const double base = rr > 0 ? std::pow(2 * rr / (1 - rr * rr), 2.0 / 3.0) : 1.0;
      L = static_cast<int>(std::lround(base * std::cbrt(static_cast<double>(n))));
    }
    L = std::clamp(L, 1, std::max(1, n / 2));
    rd.block_length = L;
  }
  // Centred residuals, inflated by sqrt(n / dof) for the variance lost to fitting.
  double mean = 0;
  for (double v : sol.r) mean += v;
  mean /= n;
  const double infl = std::sqrt(static_cast<double>(n) / res.dof);
  std::vector<double> e(n);
  for (int i = 0; i < n; ++i) e[i] = (sol.r[i] - mean) * infl;
  std::vector<int> seg = pb.segment_starts;
  if (seg.empty() || seg[0] != 0) seg.insert(seg.begin(), 0);
  seg.push_back(n);
  Rng brng(opt.seed ^ 0xb0075742ULL);
  std::vector<std::vector<double>> draws(core.p);
  std::vector<double> off(n);
  int failed = 0;
  for (int b = 0; b < opt.bootstrap_samples; ++b) {
    if (!block) {
      for (int i = 0; i < n; ++i) off[i] = e[brng.Below(static_cast<std::uint64_t>(n))] - sol.r[i];
    } else {
      for (std::size_t s = 0; s + 1 < seg.size(); ++s) {
        const int a0 = seg[s], a1 = seg[s + 1], len = a1 - a0;
        const int Ls = std::min(L, len);
        int i = a0;
        while (i < a1) {
          const int st = a0 + static_cast<int>(brng.Below(static_cast<std::uint64_t>(len - Ls + 1)));
          for (int k = 0; k < Ls && i < a1; ++k, ++i) off[i] = e[st + k] - sol.r[i];
        }
      }
    }
    SolveOutcome o = SolveOnce(core, sol.estimated, sol.theta, &off, sol.prior_weight);
    if (!o.ok) {
      ++failed;
      continue;
    }
    for (int j : sol.estimated) draws[j].push_back(o.theta[j]);
  }
  const int good = opt.bootstrap_samples - failed;
  if (failed > 0)
    res.warnings.push_back(std::to_string(failed) + " of " + std::to_string(opt.bootstrap_samples) +
                           " bootstrap refits failed and were left out");
  if (good >= 20) {
    if (block) rd.correction = Correction::kBlockBootstrap;
    else if (rd.correction == Correction::kEffectiveSampleSize) rd.correction = Correction::kNone;
    for (int j : sol.estimated) {
      ParameterResult& pr = res.parameters[j];
      const std::vector<double>& d = draws[j];
      double m = 0, v = 0;
      for (double x : d) m += x;
      m /= static_cast<double>(d.size());
      for (double x : d) v += (x - m) * (x - m);
      pr.bootstrap_sd = std::sqrt(v / (static_cast<double>(d.size()) - 1));
      if (sol.side[j] == BoundSide::kLower)
        pr.ci = Interval{sol.theta[j], Quantile(d, level), true};
      else if (sol.side[j] == BoundSide::kUpper)
        pr.ci = Interval{Quantile(d, 1 - level), sol.theta[j], true};
      else
        pr.ci = Interval{Quantile(d, 0.5 - 0.5 * level), Quantile(d, 0.5 + 0.5 * level), false};
      pr.ci_method = block ? IntervalKind::kBootstrapBlock : IntervalKind::kBootstrapResidual;
      if (!pr.note.empty() && in_null[j]) pr.ci.reset();
    }
  } else {
    res.warnings.push_back("too few successful bootstrap refits: Wald intervals are reported");
  }
}

}  // namespace twistfit::fit::internal
