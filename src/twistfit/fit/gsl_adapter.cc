// The one place the fit layer talks to GSL. GSL's default error handler aborts the process; it
// is switched off once (process-wide, std::call_once) and arguments are checked here instead, so
// GSL never sees an argument outside its domain. Conventions: gsl_cdf_tdist_Pinv(P, nu) returns
// t with P(T_nu <= t) = P; gsl_cdf_ugaussian_Pinv(P) likewise for N(0, 1).
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>

#include <cmath>
#include <limits>
#include <mutex>

#include "twistfit/fit/internal.h"
#include "twistfit/fit/least_squares.h"

namespace twistfit::fit {
namespace {
void GslOnce() {
  static std::once_flag flag;
  std::call_once(flag, [] { gsl_set_error_handler_off(); });
}
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

double StudentTQuantile(double p, double dof) {
  GslOnce();
  if (!(p > 0 && p < 1) || !(dof > 0) || !std::isfinite(dof)) return kNaN;
  return gsl_cdf_tdist_Pinv(p, dof);
}

namespace internal {
double NormalQuantile(double p) {
  GslOnce();
  if (!(p > 0 && p < 1)) return kNaN;
  return gsl_cdf_ugaussian_Pinv(p);
}

namespace {
std::uint64_t SplitMix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

Rng::Rng(std::uint64_t seed) {
  for (auto& s : s_) s = SplitMix(seed);
}
std::uint64_t Rng::Next() {
  const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return result;
}
double Rng::Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
std::uint64_t Rng::Below(std::uint64_t n) {
  // 53 random bits scaled to [0, n): exact enough for n << 2^53 (bias < n / 2^53).
  const auto k = static_cast<std::uint64_t>(Uniform() * static_cast<double>(n));
  return k < n ? k : n - 1;
}
double Rng::Normal() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  double u1 = Uniform();
  while (u1 <= 0) u1 = Uniform();
  const double u2 = Uniform();
  const double rad = std::sqrt(-2 * std::log(u1));
  const double ang = 2 * M_PI * u2;
  spare_ = rad * std::sin(ang);
  have_spare_ = true;
  return rad * std::cos(ang);
}
}  // namespace internal
}  // namespace twistfit::fit
