// Internal to the model layer (not a contract; tests/common/test_architecture.cc keeps other
// layers from including it): one function per evaluator, each for finite x >= 0 (the
// dispatcher in master_curve.cc handles sign, -0, inf and NaN), and the GSL adapter.
#pragma once

#include <cmath>
#include <functional>
#include <limits>

#include "twistfit/model/master_curve.h"

namespace twistfit::model::internal {

MasterPoint ExactMaster(double x);
MasterPoint FastMaster(double x);
// The batch form of `fast` for any doubles (sign, inf, NaN handled as in EvaluateMaster): one
// loop in the table's translation unit, so the per-point work inlines and pipelines.
void FastMasterSpan(const double* x, MasterPoint* out, std::size_t n);
// The columns of EvaluateMasterColumns (master_curve.h) for `fast`: f, f' and (d2fdx2 not null)
// f'' of FastMasterSpan's points, bit for bit; copy: which compiled copy of the loop runs.
void FastMasterColumns(const double* x, double* f, double* dfdx, double* d2fdx2, std::size_t n, SimdCopy copy);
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

// The GSL adapter (gsl_adapter.cc), the only place the model layer talks to GSL.
// - GSL's default error handler aborts the process; it is switched off once (thread-safe
//   static initialisation) and every call uses the _e variant, returning NaN on failure.
// - Argument convention: GSL's complete elliptic integrals take the MODULUS k (not m = k^2):
//   gsl_sf_ellint_Kcomp(k), gsl_sf_ellint_Ecomp(k); Carlson R_F(x, y, z), R_D(x, y, z).
namespace twistfit::model::gsl {

double EllipticK(double k);  // K(k), modulus k in [0, 1)
double EllipticE(double k);  // E(k), modulus k in [0, 1]
double CarlsonRF(double x, double y, double z);
double CarlsonRD(double x, double y, double z);

struct Quadrature {
  double value;
  double abserr;
  bool ok;
};
// Adaptive Gauss-Kronrod (QAG, 61-point rule) of fn over [lo, hi] to relative tolerance epsrel.
Quadrature Integrate(const std::function<double(double)>& fn, double lo, double hi, double epsrel);

}  // namespace twistfit::model::gsl
