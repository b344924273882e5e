#include "twistfit/model/hertz.h"

#include <cmath>
#include <numbers>

namespace twistfit::model {

double EffectiveYoungModulus(double E1, double nu1, double E2, double nu2) {
  // A rigid body (E = inf) contributes nothing: (1 - nu^2)/inf = 0.
  return 1.0 / ((1.0 - nu1 * nu1) / E1 + (1.0 - nu2 * nu2) / E2);
}

double RelativeRadius(double R1, double R2) { return 1.0 / (1.0 / R1 + 1.0 / R2); }

double ContactRadius(double P, double R, double Estar) {
  return std::cbrt(3.0 * P * R / (4.0 * Estar));
}

double Approach(double P, double R, double Estar) {
  const double a = ContactRadius(P, R, Estar);
  return a * a / R;
}

double PeakPressure(double P, double a) { return 3.0 * P / (2.0 * std::numbers::pi * a * a); }

double MeanPressure(double P, double a) { return P / (std::numbers::pi * a * a); }

double EffectiveShearModulus(double G1, double G2) { return 1.0 / (1.0 / G1 + 1.0 / G2); }

double ShearModulus(double E, double nu) { return E / (2.0 * (1.0 + nu)); }

}  // namespace twistfit::model
