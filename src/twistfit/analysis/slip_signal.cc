// The signal pieces of the slip analysis (slip_internal.h): the model's window constants, medians,
// the AR(1) noise of residuals, the window's line and the twist scale from the rise.
#include <algorithm>
#include <cmath>
#include <iterator>

#include "twistfit/analysis/slip_internal.h"
#include "twistfit/model/master_curve.h"

namespace twistfit::analysis::slip {
namespace {

constexpr double kFinf = model::kFullSlipF;

// x at which the exact curve reaches f = frac * 3 pi/16 (bisection; f is increasing).
double XAtFraction(double frac) {
  double lo = 0, hi = 20;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (model::EvaluateMaster(model::Evaluator::kExact, mid).f < frac * kFinf ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

const Constants& Model() {
  static const Constants c = [] {
    Constants k;
    for (std::size_t i = 0; i < std::size(k.levels); ++i) k.x_level[i] = XAtFraction(k.levels[i]);
    k.x_window = XAtFraction(1 - kWindowDeficit);
    return k;
  }();
  return c;
}

double PlateauFraction(double x) {
  if (!(x > 0)) return 0;
  return model::EvaluateMaster(model::Evaluator::kFast, x).f / kFinf;
}

std::vector<double> MovingMedian(const std::vector<double>& v, std::size_t h) {
  // A sorted copy of the window, updated by one removal and one insertion per step: O(n h).
  std::vector<double> out(v.size()), win;
  win.reserve(2 * h + 2);
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < std::min(n, h); ++i) win.insert(std::upper_bound(win.begin(), win.end(), v[i]), v[i]);
  for (std::size_t i = 0; i < n; ++i) {
    if (i + h < n) win.insert(std::upper_bound(win.begin(), win.end(), v[i + h]), v[i + h]);
    if (i > h) win.erase(std::lower_bound(win.begin(), win.end(), v[i - h - 1]));
    out[i] = win[win.size() / 2];
  }
  return out;
}

Noise SerialNoise(const std::vector<double>& e, std::size_t params, double rho_floor) {
  Noise r;
  const std::size_t n = e.size();
  if (n < params + 2) return r;
  double ss = 0, s1 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ss += e[i] * e[i];
    if (i) s1 += e[i] * e[i - 1];
  }
  // The lag-1 autocorrelation about an estimated mean is biased low by (1 + 4 rho)/n for AR(1)
  // (Kendall 1954; Marriott and Pope 1954): corrected to first order, which matters for the
  // offset's few points.
  const double r1 = ss > 0 ? s1 / ss : 0.0;
  r.rho = r1 <= 0 ? 0.0 : std::clamp(r1 + (1 + 4 * r1) / static_cast<double>(n), 0.0, 0.99);
  r.rho = std::max(r.rho, std::min(rho_floor, 0.99));
  const double dn = static_cast<double>(n);
  r.n_eff = std::max(1.0, dn * (1 - r.rho) / (1 + r.rho));
  // Residuals about fitted parameters of a correlated series have E[ss] ~ sigma^2 (n - p n/n_eff)
  // (each fitted parameter absorbs n/n_eff points' worth of variance), not sigma^2 (n - p).
  r.sd = std::sqrt(ss / std::max(dn - static_cast<double>(params) * dn / r.n_eff, 0.5 * dn / r.n_eff));
  r.se_mean = r.sd / std::sqrt(r.n_eff);
  r.dof = std::max(1.0, std::floor(r.n_eff) - static_cast<double>(params));
  return r;
}

Line FitLine(const std::vector<double>& u, const std::vector<double>& m) {
  Line l;
  const std::size_t n = u.size();
  double ub = 0, mb = 0;
  for (std::size_t i = 0; i < n; ++i) ub += u[i], mb += m[i];
  ub /= static_cast<double>(n), mb /= static_cast<double>(n);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) sxx += (u[i] - ub) * (u[i] - ub), sxy += (u[i] - ub) * (m[i] - mb);
  if (!(sxx > 0)) return l;
  l.slope = sxy / sxx;
  std::vector<double> e(n);
  for (std::size_t i = 0; i < n; ++i) e[i] = m[i] - mb - l.slope * (u[i] - ub);
  l.noise = SerialNoise(e, 2);
  // Var(slope) = s^2/Sxx for white noise; AR(1) inflates it by about (1 + rho)/(1 - rho).
  l.se = l.noise.sd / std::sqrt(sxx) * std::sqrt((1 + l.noise.rho) / (1 - l.noise.rho));
  return l;
}

double TwistScale(const std::vector<double>& u, const std::vector<double>& smooth, double plateau) {
  const Constants& k = Model();
  std::vector<double> est;
  for (std::size_t l = 0; l < std::size(k.levels); ++l) {
    const double level = k.levels[l] * plateau;
    for (std::size_t j = 1; j < u.size(); ++j) {
      if (smooth[j] < level) continue;
      const double d = smooth[j] - smooth[j - 1];
      const double w = d > 0 ? std::clamp((level - smooth[j - 1]) / d, 0.0, 1.0) : 1.0;
      const double uL = u[j - 1] + w * (u[j] - u[j - 1]);
      if (uL > 0) est.push_back(uL / k.x_level[l]);
      break;
    }
  }
  return Median(est);
}

}  // namespace twistfit::analysis::slip
