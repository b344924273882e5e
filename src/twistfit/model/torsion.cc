#include "twistfit/model/torsion.h"

#include <numbers>

namespace twistfit::model {

Moment TwistMoment(const Params& p, double P, double beta, double omega, Evaluator e) {
  return TwistMoment(p, P, beta, omega, e, nullptr);
}

Moment TwistMoment(const Params& p, double P, double beta, double omega, Evaluator e,
                   MomentGradient* grad) {
  if (P == 0) {  // no contact: nothing transmits a moment
    Moment m;
    m.stick_ratio = 0;
    if (grad) *grad = {};
    return m;
  }
  const double x = DimensionlessTwist(p, P, beta);
  return MomentFromMaster(p, P, x, omega, EvaluateMaster(e, x), grad);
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
