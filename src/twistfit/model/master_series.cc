// The `series` evaluator: the corrected two-term Deresiewicz relations (seed Eqs. 14-18 with
// the errata of ../shared/docs/model.md), inverted in closed form:
//   s = 2 - sqrt(1 + 8x) = (1 - 3f/2)^(1/2),  f = 2/3 (1 - s^2),  kp^2 = (4s - 1)/3  (Eq. 15)
//   f'(x) = (16/3) s/(2 - s)  (the inverse of the compliance, Eq. 18),  f'' = -(128/3)/(2 - s)^3
// The stick radius vanishes at s = 1/4 (x = 33/128): beyond it the relations have no physical
// meaning (valid = false), and at x = 3/8 the moment saturates at 2/3, 13 % above 3 pi/16.
#include <algorithm>
#include <cmath>

#include "master_internal.h"

namespace twistfit::model::internal {

MasterPoint SeriesMaster(double x) {
  if (x >= 0.375) return {2.0 / 3, 0, 0, 0, false};
  const double r = std::sqrt(1 + 8 * x);
  const double one_minus_s = 8 * x / (r + 1);  // = r - 1 without cancellation
  const double s = 1 - one_minus_s;
  const double f = 2.0 / 3 * one_minus_s * (1 + s);
  const double kp = std::sqrt(std::max(0.0, (4 * s - 1) / 3));
  const double t = 2 - s;  // = 1 + one_minus_s
  return {f, 16.0 / 3 * s / t, -128.0 / 3 / (t * t * t), kp, x <= kSeriesValidMaxX};
}

}  // namespace twistfit::model::internal
