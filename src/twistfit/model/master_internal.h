// Internal: one function per evaluator, each for finite x >= 0 (the dispatcher in
// master_curve.cc handles sign, -0, inf and NaN).
#pragma once

#include <cmath>
#include <limits>

#include "twistfit/model/master_curve.h"

namespace twistfit::model::internal {

MasterPoint ExactMaster(double x);
MasterPoint FastMaster(double x);
// The batch form of `fast` for any doubles (sign, inf, NaN handled as in EvaluateMaster): one
// loop in the table's translation unit, so the per-point work inlines and pipelines.
void FastMasterSpan(const double* x, MasterPoint* out, std::size_t n);
MasterPoint LubkinMaster(double x);
MasterPoint SeriesMaster(double x);

// Everything but the evaluator itself: NaN in gives NaN out, +-inf gives `at_infinity`, and the
// symmetry f(-x) = -f(x), f''(-x) = -f''(x) (f' and kp even; -0 gives -0). `eval` takes x >= 0.
template <class NonNegative>
inline MasterPoint WithSymmetry(double x, const MasterPoint& at_infinity, NonNegative eval) {
  if (std::isnan(x)) {
    constexpr double n = std::numeric_limits<double>::quiet_NaN();
    return {n, n, n, n, false};
  }
  const double ax = std::fabs(x);
  MasterPoint p = std::isinf(ax) ? at_infinity : eval(ax);
  if (std::signbit(x)) {
    p.f = -p.f;
    p.d2fdx2 = -p.d2fdx2;
  }
  return p;
}

// The exact curve in extended precision for x >= 0: out = {f, f', f'', kp}. Used to build the
// `fast` tables; on x86-64 long double has a 64-bit significand (eps 5.4e-20).
void ExactMasterExtended(long double x, long double out[4]);

// Above this x the plateau is reached in double: f = 3 pi/16 rounds exactly and kp^3 < 1e-300.
inline constexpr double kExactPlateauX = 400.0;

}  // namespace twistfit::model::internal
