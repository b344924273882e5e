// twistfit/analysis/slip.h — the friction coefficient from the full-slip (sliding) torque.
//
// THE MEASUREMENT (seed Eq. 13, ../shared/docs/model.md)
//   Two fruits (or a fruit and a plate) pressed together by P and twisted until they slide.
//   In full slip the stick region has vanished and the moment is M_max = 3 pi mu P a/16, so
//       mu = 16 M_slip / (3 pi P a)                     (model::MuFromSlipTorque)
//   with M_slip [N.m] the sliding torque, P [N] the normal force, a [m] the contact radius.
//   The viscous moment eta omega a^3 f'(x) vanishes in full slip (f' = (16/3) kp^3 -> 0): the
//   plateau is pure friction whatever the twist rate.
//
// THE WINDOW (found without being told; SlipOptions::window overrides it)
//   Per test: the twist direction is taken from the data (a negative twist is mirrored), the
//   torque zero offset is removed (below), and the loading branch is the first monotone run of
//   the twist from the start of motion. On it:
//   1. the plateau level is first taken as the median torque of the last quarter of the twist;
//   2. the twist scale beta_s = mu P/(G a^2) (x = beta/beta_s in the master curve) is the median
//      over the levels L = 0.5, 0.65, 0.8 of u_L / x_L, where u_L is the twist at which the
//      moving median of the torque (half-width n/100 points, 2 to 10) first reaches L times the
//      plateau and f(x_L) = L 3 pi/16 on the exact curve;
//   3. the window starts where the model says the remaining deficit 1 - f(x)/f(inf) is below
//      1e-3 (x >= x_1e-3, about 0.6 twist scales; near the plateau 3 pi/16 - f ~ 4 kp^3/(3 pi),
//      kp ~ 4 exp(-1 - 4 pi x/3)), and after a stick-slip overshoot has settled: a peak of the
//      moving median more than max(5 se, 1 %) above the plateau makes the window start where
//      the moving median first comes back within max(3 se, 0.5 %) of it;
//   4. the window ends at the end of the loading branch (a reversal or the last point);
//   5. steps 2-4 are repeated twice with the plateau from the window.
//   What is left of the approach is corrected: M_slip = mean(M_i) / mean(f(x_i)/f(inf)) over
//   the window (the correction is reported; its uncertainty, the change under beta_s x/÷ 1.3,
//   enters the torque's). Points whose normal force is below 5 % of the test's median are not
//   in contact and never in the window.
//   Full slip is accepted when the window has >= 5 points, spans >= 0.25 twist scales, and the
//   upper confidence bound of its slope, as a fraction of the full-stick stiffness
//   S0 = 256 M_slip/(9 pi beta_s), means a stick ratio kp = (S/S0)^(1/3) <= 0.3 (so the stick
//   region has vanished to within what the data resolve). Otherwise the status is no_full_slip
//   and, when the loading curve allows it, `extrapolated` holds mu from a fit of the loading
//   curve with the exact model (FitTorsion with the `fast` evaluator, the exact curve to <= 4 ulp;
//   a held at the given value): the plateau the curve
//   heads for, labelled as such, never the headline mu.
//
// UNCERTAINTY (GUM: first-order propagation, Welch-Satterthwaite degrees of freedom)
//   torque: the window mean's standard error from the residuals about the corrected plateau,
//     with the serial correlation taken into account: lag-1 autocorrelation rho (>= 0),
//     n_eff = n (1 - rho)/(1 + rho), se = s/sqrt(n_eff), dof floor(n_eff) - 1 (AR(1));
//   torque_offset: the offset's standard error (dof = points - 1); plateau_correction: above;
//   P: the window mean of the normal-force channel, se as for the torque (0 with --P);
//   a: --a-sd (0 without, and a warning), or Hertz with R_sd / Estar_sd.
//   mu's relative variance is the sum of the relative variances, P's weighted by (4/3)^2 when a
//   comes from Hertz (a ~ P^(1/3), so mu ~ M P^(-4/3)); the interval is
//   mu (1 -/+ t_{nu,(1+level)/2} u_rel). uncertainty_budget gives each part's share of the
//   variance of mu (shares sum to 1) and names the dominant one.
//
// TORQUE ZERO OFFSET: the mean torque of the points at rest before the twist starts (twist
//   within 1e-4 of its range of the first point, the last of them dropped), of the unloaded
//   points (|P| < 5 % of the median) at the start and of those at the end (the return of the
//   normal force to zero): the torque there is the instrument's zero. At least 3 points; else
//   0 and a warning. SlipOptions::torque_offset overrides. It is subtracted before anything.
//
// HERTZ (a from the load, model::ContactRadius): a = (3 P R_rel/(4 E*))^(1/3) with
//   R       the radius of curvature of each fruit at the contact [m] (both taken as spheres of
//           radius R): R_rel = R/2 for two fruits, R_rel = R for a fruit on a flat plate (plate);
//   E*      the pair's effective modulus [Pa], 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2
//           (a rigid plate: 1/E* = (1 - nu^2)/E of the fruit), from a compression test.
//   The same meaning of R in `fit --hertz` and a batch's hertz column (hertz_option.h).
//
// REPEATS: every test (several files, or several steps of one file) is one repeat with its own
//   window and mu. With two or more, `mean` is the mean of the ok repeats' mu with the interval
//   mean -/+ t_{k-1} sd/sqrt(k), widened by a's relative uncertainty when a is common to all
//   (--a with --a-sd) since repeats cannot average that out. The status is ok only when every
//   repeat is ok.
//
// STATUSES: "ok"; "no_full_slip" (the test never reached full slip, or the window given does
//   not lie in it). Bad input (no torque, no normal force and no P, a window given with fewer
//   than 5 points, P zero) throws InputError / UsageError naming the test and the window.
//
// Thread-safety: SlipAnalysis is a pure function of (tests, options); no global state.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>  // ToJson's return type only: the full header costs ~3 s of CPU in every TU

#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::analysis {

struct SlipHertz {
  double R = 0;      // radius of each fruit at the contact [m] (see above)
  double Estar = 0;  // the pair's effective Young's modulus E* [Pa]
  bool plate = false;  // a fruit on a flat plate (R_rel = R) instead of two fruits (R_rel = R/2)
  double R_sd = 0, Estar_sd = 0;  // standard uncertainties (0 = not given)
};

struct SlipOptions {
  std::optional<double> a, a_sd;           // measured contact radius and its sd [m]
  std::optional<SlipHertz> hertz;          // or a from Hertz
  bool P_from_option = false;              // the tests' P_N came from --P (provenance; sd 0)
  std::optional<double> window_lo, window_hi;  // --window LO:HI [rad, the instrument's twist]
  std::optional<double> torque_offset;     // [N.m]; unset: estimated from the data
  double level = 0.95;                     // confidence level of the intervals
};

// A value with its standard uncertainty and interval at the result's level.
struct SlipValue {
  double value = 0;
  double sd = 0;             // standard uncertainty (0: none known)
  double dof = 1e300;        // effective degrees of freedom of sd
  double lo = 0, hi = 0;     // interval at SlipResult::level
  bool has_interval = false;
};

struct SlipWindow {
  std::size_t first = 0, last = 0;  // indices into the test's arrays (inclusive)
  std::size_t points = 0;           // points used (in contact, finite)
  double start_rad = 0, end_rad = 0;  // twist at the ends (instrument's sign and zero)
  std::optional<double> start_s, end_s;  // time at the ends (when the test has a time channel)
  bool automatic = true;
  double x_start = 0, x_end = 0;   // the ends in twist scales (x of the master curve)
  double deficit_start = 0;        // model deficit 1 - f(x)/f(inf) at the start
  double correction = 0;           // M_slip / mean(M) - 1 (what the approach left)
  double slope_Nm_per_rad = 0, slope_upper = 0;  // torque slope over the window, its upper bound
  double stick_ratio_upper = 0;    // (slope_upper/S0)^(1/3), 0 when the slope bound is <= 0
};

struct SlipBudget {  // shares of the variance of mu (sum 1; all 0 when nothing is known)
  double torque = 0, torque_offset = 0, plateau_correction = 0, P = 0, a = 0;
  std::string dominant;  // the largest share's name
};

struct SlipRepeat {
  std::string source;
  std::string status;  // "ok" | "no_full_slip"
  std::vector<std::string> warnings;
  int sign = 1;        // -1 when the twist was negative (mirrored)
  std::optional<SlipWindow> window;
  SlipValue torque_slip, P, a, mu;     // mu only meaningful when window is set
  std::optional<SlipValue> torque_peak, mu_static;  // a peak before the plateau
  SlipValue torque_offset;
  std::string torque_offset_source;    // "rest_start", "unloaded_start", "unloaded_end" joined by +, "option", "none"
  std::size_t torque_offset_points = 0;
  std::string P_source;                // "channel" | "option"
  std::string a_source;                // "option" | "hertz"
  double twist_scale_rad = 0;          // beta_s = mu P/(G a^2) from the loading curve (0: unknown)
  double lag1_autocorrelation = 0, effective_points = 0;
  SlipBudget budget;
  struct Extrapolated {                // no_full_slip only
    SlipValue mu, torque_max;
    std::string fit_status, note;
  };
  std::optional<Extrapolated> extrapolated;
  std::size_t branch_first = 0, branch_last = 0;  // the loading branch (indices, inclusive)
};

struct SlipResult {
  std::string status;
  std::vector<std::string> warnings;
  double level = 0.95;
  std::vector<SlipRepeat> repeats;
  struct Mean {                      // two or more repeats
    SlipValue mu;
    std::optional<SlipValue> mu_static;
    double sd = 0;                   // between-repeat standard deviation of mu
    std::size_t n = 0;               // repeats averaged (the ok ones)
    double share_between = 1, share_a = 0;  // variance shares of the mean's uncertainty
  };
  std::optional<Mean> mean;
  bool usable() const { return status == "ok"; }
};

// Throws UsageError for contradictory options (--a and --hertz, neither), InputError for data
// it cannot use (no torque, no normal force, a given window with < 5 points, P = 0).
SlipResult SlipAnalysis(const std::vector<TorsionTest>& tests, const SlipOptions& options);

// The JSON report of ../shared/docs/cli.md ("schema": "twistfit.slip/1").
nlohmann::ordered_json ToJson(const SlipResult& r, const std::vector<std::string>& files);

}  // namespace twistfit::analysis
