#include "twistfit/model/torsion.h"

#include <numbers>

namespace twistfit::model {

double DimensionlessTwist(const Params& p, double P, double beta) {
  return (p.G * p.a) * (p.a * beta) / (p.mu * P);
}

Moment TwistMoment(const Params& p, double P, double beta, double omega, Evaluator e) {
  return TwistMoment(p, P, beta, omega, e, nullptr);
}

Moment TwistMoment(const Params& p, double P, double beta, double omega, Evaluator e,
                   MomentGradient* grad) {
  Moment m;
  if (P == 0) {  // no contact: nothing transmits a moment
    m.stick_ratio = 0;
    if (grad) *grad = {};
    return m;
  }
  const double x = DimensionlessTwist(p, P, beta);
  const MasterPoint mp = EvaluateMaster(e, x);
  const double a3 = p.a * p.a * p.a;
  const double muPa = p.mu * P * p.a;
  m.elastic = muPa * mp.f;
  m.stiffness = p.G * a3 * mp.dfdx;
  m.viscous = p.eta * omega * a3 * mp.dfdx;
  m.total = m.elastic + m.viscous;
  m.stick_ratio = mp.kp;
  m.valid = mp.valid;
  if (grad) {
    const double xf1 = x * mp.dfdx, xf2 = x * mp.d2fdx2;
    const double ev = p.eta * omega * a3;
    grad->d_mu = P * p.a * (mp.f - xf1) - ev * xf2 / p.mu;
    grad->d_G = (muPa * xf1 + ev * xf2) / p.G;
    grad->d_eta = omega * a3 * mp.dfdx;
    grad->d_a = p.mu * P * (mp.f + 2 * xf1) + p.eta * omega * p.a * p.a * (3 * mp.dfdx + 2 * xf2);
  }
  return m;
}

double FullSlipTorque(double mu, double P, double a) {
  return 3 * std::numbers::pi * mu * P * a / 16;
}

double MuFromSlipTorque(double torque, double P, double a) {
  return 16 * torque / (3 * std::numbers::pi * P * a);
}

double InitialStiffness(double G, double a) { return 16 * G * a * a * a / 3; }

double StickRadius(const Params& p, double P, double beta, Evaluator e) {
  if (P == 0) return 0;
  return p.a * EvaluateMaster(e, DimensionlessTwist(p, P, beta)).kp;
}

}  // namespace twistfit::model
