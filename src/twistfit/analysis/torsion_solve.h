// twistfit/analysis/torsion_solve.h — internal to analysis (torsion_fit.cc): the solves of one
// torsion fit. The parameters (mu, G, eta, a shared or per test; the nuisance parameters M* of
// each Masing branch and the torque zero offsets) with their bounds and data starts, one solve
// on the engine (fit/least_squares.h), the default physical bounds enforced only when the open
// solve leaves them, and the deterministic restarts when a fit looks wrong.
#pragma once

#include <vector>

#include "twistfit/analysis/branches.h"
#include "twistfit/analysis/lack_of_fit.h"
#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/analysis/torsion_problem.h"
#include "twistfit/analysis/torsion_starts.h"
#include "twistfit/fit/least_squares.h"

namespace twistfit::analysis {

// Deterministic restarts over the identifiable combinations (torsion_fit.h): the slip torque
// (mu a), the initial stiffness (G a^3) and the time constant eta/G, each moved by a factor
// from the data start; `data_start` drops a user's --start (a far start stays where it began).
struct Restart {
  double mu = 1, G = 1, tau = 1;
  bool data_start = false;
};

// What every solve of one FitTorsion call shares: the tests' series, the options, the reference
// radius of the data starts, the data's noise and the torque-offset plan (built once).
struct Fitter {
  const std::vector<TorsionTest>& tests;
  const TorsionFitOptions& o;
  const std::vector<TestSeries>& branches;
  const NoiseProfile& noise;
  const std::vector<char>& offset_free;
  bool a_identifiable = false;
  double a_ref = 0;
  fit::FitOptions engine;  // the interval check may ask for profile intervals (CheckIntervals)
  std::vector<Starts> starts;  // DataStarts of each test at a_ref: the same for every solve, so formed once

  // The parameters mu, G, eta, a (shared or per test) with their bounds and starts.
  std::vector<fit::ParameterSpec> BaseSpecs(bool viscous, bool default_bounds, const Restart& rs, Layout& L) const;

  // The nuisance parameters: M* of each Masing branch, the torque zero offsets.
  void NuisanceSpecs(std::vector<fit::ParameterSpec>& specs, Layout& L) const;

  // One solve (the default physical bounds enforced or not, from one restart).
  Attempt Once(bool viscous, model::Evaluator ev, bool default_bounds, const Restart& rs) const;

  // The default physical bounds are enforced by a second solve only when the first, on the
  // open log scale, leaves them (or fails): finite bounds make Ceres add a projected line
  // search with an extra Jacobian per iteration (least_squares.h).
  Attempt Bounded(bool viscous, model::Evaluator ev, const Restart& rs) const;

  // The start from the data first; only a fit that looks wrong (not converged, a parameter at a
  // bound, a misfit beyond the noise) is repeated from the deterministic restarts, and the
  // lowest SSE wins. A good fit costs nothing extra.
  Attempt Run(bool viscous, model::Evaluator ev) const;

  // The model's torque at the attempt's parameters, point by point.
  std::vector<double> Predictions(const Attempt& at, model::Evaluator e) const;
};

}  // namespace twistfit::analysis
