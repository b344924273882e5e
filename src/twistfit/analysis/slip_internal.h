// Internal pieces of the slip analysis (slip.h), shared by slip.cc and the tests.
#pragma once

#include <cstddef>
#include <vector>

namespace twistfit::analysis::slip {

// The window starts where the model's remaining deficit 1 - f(x)/f(inf) falls below this.
inline constexpr double kWindowDeficit = 1e-3;
// Points with |P| below this fraction of the test's median are not in contact.
inline constexpr double kContactFraction = 0.05;
// Full slip: the upper bound of the window's stick ratio (S/S0)^(1/3) must not exceed this,
// and the window must span at least kMinWindowX twist scales.
inline constexpr double kMaxStickRatio = 0.3;
inline constexpr double kMinWindowX = 0.25;
// The relative uncertainty of the twist scale assumed for the plateau correction.
inline constexpr double kTwistScaleFactor = 1.3;

struct Constants {
  double levels[3] = {0.5, 0.65, 0.8};
  double x_level[3] = {0, 0, 0};  // f(x_level) = level * 3 pi/16 on the exact curve
  double x_window = 0;            // 1 - f(x_window)/f(inf) = kWindowDeficit
};
const Constants& Model();  // computed once (thread-safe static)

// Median (upper median for an even count); 0 for an empty vector.
double Median(std::vector<double> v);

// f(x)/f(inf) on the master curve (fast evaluator); 0 for x <= 0.
double PlateauFraction(double x);

// Centred moving median of half-width h (shrinking at the ends).
std::vector<double> MovingMedian(const std::vector<double>& v, std::size_t h);

// Residual scatter with AR(1) serial correlation: lag-1 autocorrelation r1 corrected for its
// bias, rho = r1 + (1 + 4 r1)/n (0 when r1 <= 0), at least rho_floor, at most 0.99;
// n_eff = n (1 - rho)/(1 + rho); sd^2 = ss/(n - params n/n_eff); se_mean = sd/sqrt(n_eff);
// dof = floor(n_eff) - params (>= 1).
struct Noise {
  double sd = 0, rho = 0, n_eff = 0, se_mean = 0, dof = 1;
};
Noise SerialNoise(const std::vector<double>& residuals, std::size_t params, double rho_floor = 0);

// Least-squares line m = c + slope u, slope's standard error with the AR(1) inflation.
struct Line {
  double slope = 0, se = 0;
  Noise noise;
};
Line FitLine(const std::vector<double>& u, const std::vector<double>& m);

// Twist scale beta_s from the rise of the (smoothed) torque towards `plateau`: median over the
// levels of u_L / x_L (slip.h); 0 when the torque never reaches the levels.
double TwistScale(const std::vector<double>& u, const std::vector<double>& smooth, double plateau);

}  // namespace twistfit::analysis::slip
