// The `lubkin` evaluator: the seed paper's route, literally. Kept to show where it fails:
// - K(k), E(k) from the modulus k = sqrt(1 - kp^2), which rounds to 1 near full slip, so the
//   Newton solve of Eq. 10 for kp stalls (fails now and then from x = 0.14, always beyond 1.209);
// - Eq. 12 is a sum of terms of size ~7 that cancel to a moment of order 1 - kp near full stick.
// Returns valid = false (and NaN) where Newton does not converge or the quadrature fails.
#include <cmath>
#include <numbers>

#include "master_internal.h"

namespace twistfit::model::internal {
namespace {

constexpr double kPi = std::numbers::pi;

// Seed Eq. 12 divided by mu P a.
double LubkinEq12(double kp, bool* ok) {
  const double k2 = 1 - kp * kp;
  const double k = std::sqrt(k2);
  const double K = gsl::EllipticK(k), E = gsl::EllipticE(k);
  const double D = (K - E) / k2;
  auto i1 = gsl::Integrate([kp](double al) {
    const double s = std::sin(al);
    const double w = 1 - kp * kp * s * s;
    return std::asin(kp * s) / (w * std::sqrt(w));
  }, 0, kPi / 2, 1e-13);
  auto i2 = gsl::Integrate([kp](double al) {
    const double s = std::sin(al);
    return std::asin(kp * s) / std::sqrt(1 - kp * kp * s * s);
  }, 0, kPi / 2, 1e-13);
  *ok = i1.ok && i2.ok && std::isfinite(K) && std::isfinite(E);
  return (3 * kPi * kPi / 4 + kp * k2 * (6 * K + (4 * kp * kp - 3) * D) - 3 * k * K * std::asin(kp) -
          3 * k2 * (K * i1.value - D * i2.value)) /
         (4 * kPi);
}

}  // namespace

MasterPoint LubkinMaster(double x) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  if (x == 0) return {0, 16.0 / 3, -128.0 / 3, 1, true};
  // Start from the two-term series (small x) or the full-slip asymptote.
  double kp = x < 0.2 ? std::sqrt(std::max(0.05, (4 * (2 - std::sqrt(1 + 8 * x)) - 1) / 3))
                      : 4 * std::exp(-1 - 4 * kPi * x / 3);
  bool converged = false;
  for (int it = 0; it < 60; ++it) {
    const double k = std::sqrt(1 - kp * kp);
    const double K = gsl::EllipticK(k), E = gsl::EllipticE(k);
    const double r = 3 / (4 * kPi) * (K - E) - x;   // Eq. 10
    const double dxdkp = -3 * E / (4 * kPi * kp);
    double next = kp - r / dxdkp;
    if (!(next > 0)) next = kp / 2;
    if (next > 1) next = (1 + kp) / 2;
    const double step = std::fabs(next - kp);
    kp = next;
    if (step <= 4e-16 * kp) {
      converged = true;
      break;
    }
  }
  if (!converged) return {kNan, kNan, kNan, kNan, false};
  bool ok = false;
  const double f = LubkinEq12(kp, &ok);
  const double E = gsl::EllipticE(std::sqrt(1 - kp * kp));
  const double kp3 = kp * kp * kp;
  if (!ok) return {kNan, kNan, kNan, kp, false};
  return {f, 16 * kp3 / 3, -64 * kPi * kp3 / (3 * E), kp, true};
}

}  // namespace twistfit::model::internal
