// twistfit/model/torsion.h — twisting moment of two viscoelastic spheres in Hertzian contact.
//
// Model (seed Eqs. 12, 29, 33; ../shared/docs/model.md), SI units:
//   x    = G a^2 beta / (mu P)
//   M_e  = mu P a f(x)                               elastic moment           [N.m]
//   S_e  = dM_e/dbeta = G a^3 f'(x) = (16/3) G c^3   elastic stiffness        [N.m/rad]
//   M_v  = (eta omega / G) S_e = eta omega a^3 f'(x) viscous moment (Eq. 33) [N.m]
//   M    = M_e + M_v
// mu [-] friction coefficient, G [Pa] effective shear modulus of the pair, eta [Pa.s] effective
// viscosity, a [m] contact radius, P [N] normal force, beta [rad] twist, omega [rad/s] twist rate.
// Domain: mu, G, a, P > 0 and finite; eta >= 0; beta, omega any finite. P = 0 means no
// contact: every moment is 0. The model is scale-free: any positive finite values work.
// Thread-safety: all functions are pure.
#pragma once

#include "twistfit/model/master_curve.h"

namespace twistfit::model {

struct Params {
  double mu = 0;   // friction coefficient
  double G = 0;    // Pa
  double eta = 0;  // Pa.s
  double a = 0;    // m
};

struct Moment {
  double total = 0;        // M = M_e + M_v            [N.m]
  double elastic = 0;      // M_e                      [N.m]
  double viscous = 0;      // M_v                      [N.m]
  double stiffness = 0;    // dM_e/dbeta               [N.m/rad]
  double stick_ratio = 1;  // c/a
  bool valid = true;       // the evaluator's own validity flag
};

// Partial derivatives of the total moment M with respect to the parameters (analytic):
//   dM_e/dmu  = P a (f - x f')          dM_e/dG = mu P a f' x / G
//   dM_e/da   = mu P (f + 2 x f')       dM_e/deta = 0
//   dM_v/deta = omega a^3 f'            dM_v/dG = eta omega a^3 f'' x / G
//   dM_v/dmu  = -eta omega a^3 f'' x/mu dM_v/da = eta omega a^2 (3 f' + 2 x f'')
struct MomentGradient {
  double d_mu = 0, d_G = 0, d_eta = 0, d_a = 0;
};

// Dimensionless twist x = G a^2 beta / (mu P). (Inline: the fit's twist summary walks every point.)
inline double DimensionlessTwist(const Params& p, double P, double beta) {
  return (p.G * p.a) * (p.a * beta) / (p.mu * P);
}

// The moment (and, when grad != nullptr, its gradient) at dimensionless twist x from the master
// curve's point mp = EvaluateMaster(e, x): the formulas above, for callers that evaluate the
// master curve in batches (the fit). Inline so that 1/mu and 1/G leave a caller's loop.
// The same with 1/p.mu and 1/p.G given (inv_mu, inv_G: exactly those quotients), for a caller
// that forms them once per parameter vector instead of twice per point.
inline Moment MomentFromMaster(const Params& p, double P, double x, double omega, const MasterPoint& mp,
                               MomentGradient* grad, double inv_mu, double inv_G) {
  Moment m;
  const double a3 = p.a * p.a * p.a;
  const double muPa = p.mu * P * p.a;
  const double ev = p.eta * omega * a3;
  m.elastic = muPa * mp.f;
  m.stiffness = p.G * a3 * mp.dfdx;
  m.viscous = ev * mp.dfdx;
  m.total = m.elastic + m.viscous;
  m.stick_ratio = mp.kp;
  m.valid = mp.valid;
  if (grad) {
    const double xf1 = x * mp.dfdx, xf2 = x * mp.d2fdx2;
    grad->d_mu = P * p.a * (mp.f - xf1) - ev * xf2 * inv_mu;
    grad->d_G = (muPa * xf1 + ev * xf2) * inv_G;
    grad->d_eta = omega * a3 * mp.dfdx;
    grad->d_a = p.mu * P * (mp.f + 2 * xf1) + p.eta * omega * p.a * p.a * (3 * mp.dfdx + 2 * xf2);
  }
  return m;
}
inline Moment MomentFromMaster(const Params& p, double P, double x, double omega, const MasterPoint& mp,
                               MomentGradient* grad) {
  return MomentFromMaster(p, P, x, omega, mp, grad, 1 / p.mu, 1 / p.G);
}

Moment TwistMoment(const Params& p, double P, double beta, double omega,
                   Evaluator e = kDefaultEvaluator);
Moment TwistMoment(const Params& p, double P, double beta, double omega, Evaluator e,
                   MomentGradient* grad);

// Full-slip (sliding) torque M_max = 3 pi mu P a / 16 (seed Eq. 13), and its inverse
// mu = 16 M_max / (3 pi P a).
double FullSlipTorque(double mu, double P, double a);
double MuFromSlipTorque(double torque, double P, double a);

// Initial (full-stick) elastic stiffness S0 = 16 G a^3 / 3 [N.m/rad].
double InitialStiffness(double G, double a);

// Stick radius c = a kp(x) for the loading branch [m].
double StickRadius(const Params& p, double P, double beta, Evaluator e = kDefaultEvaluator);

}  // namespace twistfit::model
