// Internal: the only place the model layer talks to GSL.
// - GSL's default error handler aborts the process; it is switched off once (thread-safe
//   static initialisation) and every call uses the _e variant, returning NaN on failure.
// - Argument convention: GSL's complete elliptic integrals take the MODULUS k (not m = k^2):
//   gsl_sf_ellint_Kcomp(k), gsl_sf_ellint_Ecomp(k); Carlson R_F(x, y, z), R_D(x, y, z).
#pragma once

#include <functional>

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
