// The angular velocity derived from twist and time (internal.h, DeriveVelocity): the
// least-squares slope over a centred 5-point window of finite points.
#include <algorithm>
#include <cmath>
#include <limits>

#include "twistfit/io/internal.h"

namespace twistfit::io {

std::vector<double> DeriveVelocity(const std::vector<double>& t, const std::vector<double>& angle) {
  const std::size_t n = std::min(t.size(), angle.size());
  std::vector<double> out(n);
  DeriveVelocity(t.data(), angle.data(), n, 0, n, out.data());
  return out;
}

namespace {
// The slope of a full 5-point window of finite points: the general loop below with m = 5 and no
// tests, the same operations in the same order (so the same bits), for the common row.
[[gnu::always_inline]] inline double Slope5(const double* t, const double* a) {
  const double st = 0.0 + t[0] + t[1] + t[2] + t[3] + t[4], sa = 0.0 + a[0] + a[1] + a[2] + a[3] + a[4];
  const double tm = st / 5, am = sa / 5;
  double num = 0, den = 0;
  for (int j = 0; j < 5; ++j) {
    const double dt = t[j] - tm;
    num += dt * (a[j] - am);
    den += dt * dt;
  }
  return den > 0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

void DeriveVelocity(const double* t, const double* angle, std::size_t n, std::size_t from, std::size_t to, double* out) {
  constexpr std::size_t kHalf = 2;
  // Rows whose window lies inside [0, n) with every point finite take Slope5 (~4x fewer
  // instructions: this was a sixth of reading every step of a file without a velocity column).
  std::size_t bad = n;  // the last non-finite point before i + kHalf + 1 (n: none yet)
  for (std::size_t j = from >= kHalf ? from - kHalf : 0; j < std::min(n, from + kHalf); ++j)
    if (!(std::isfinite(t[j]) && std::isfinite(angle[j]))) bad = j;
  for (std::size_t i = from; i < to; ++i) {
    const std::size_t ahead = i + kHalf;
    if (ahead < n && !(std::isfinite(t[ahead]) && std::isfinite(angle[ahead]))) bad = ahead;
    if (i >= kHalf && ahead < n && (bad == n || bad + kHalf < i)) {
      out[i - from] = Slope5(t + i - kHalf, angle + i - kHalf);
      continue;
    }
    out[i - from] = std::numeric_limits<double>::quiet_NaN();
    const std::size_t lo = i >= kHalf ? i - kHalf : 0;
    const std::size_t hi = std::min(n - 1, i + kHalf);
    double st = 0, sa = 0;
    int m = 0;
    for (std::size_t j = lo; j <= hi; ++j) {
      if (std::isfinite(t[j]) && std::isfinite(angle[j])) { st += t[j]; sa += angle[j]; ++m; }
    }
    if (m < 2) continue;
    const double tm = st / m, am = sa / m;
    double num = 0, den = 0;
    for (std::size_t j = lo; j <= hi; ++j) {
      if (!(std::isfinite(t[j]) && std::isfinite(angle[j]))) continue;
      const double dt = t[j] - tm;
      num += dt * (angle[j] - am);
      den += dt * dt;
    }
    if (den > 0) out[i - from] = num / den;
  }
}

}  // namespace twistfit::io
