// Quantities derived from a torsion fit, with delta-method intervals.
//
//   torque_max    = 3 pi mu P a / 16   [N.m]      the full-slip torque (Lubkin), at P = the mean
//                                                 normal force of the points used
//   stiffness0    = 16 G a^3 / 3       [N.m/rad]  the initial torsional stiffness (Lubkin)
//   time_constant = eta / G            [s]        the viscous time constant of the seed's model
// a is the fitted a, or under Hertz a = (3 P R / (4 E*))^(1/3) at that P.
//
// Interval: value -+ t se, se^2 = g^T C g with g the gradient by central differences (relative
// step 1e-6) and C the fit's covariance; t = FitResult::t_quantile, the same two-sided quantile
// at the requested level and on the same degrees of freedom as the parameters' own Wald intervals
// (fit/least_squares.h). A lower end below 0 is cut at 0 and flagged (the quantities are
// positive). A quantity that depends on a parameter at its bound gets that parameter's one-sided
// interval mapped through it instead (its covariance row is 0). No covariance: no interval, a note.
#pragma once

#include <optional>
#include <vector>

#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/analysis/torsion_problem.h"

namespace twistfit::analysis {

struct DerivedSet {
  DerivedQuantity torque_max, stiffness0, time_constant;
};

// The quantities of test `test` (0-based; its own parameters where they are per test) at normal
// force P [N]. `elastic`: the elastic model (eta = 0: time_constant has no interval).
DerivedSet DeriveQuantities(const fit::FitResult& core, const Layout& layout, int test, double P,
                            const std::optional<HertzTie>& hertz, bool elastic);

// True when one of mu, G, eta, a is estimated per test in this layout (a joint fit of several
// tests with per_test parameters): then each test has its own derived quantities.
bool HasPerTestParameters(const Layout& layout);

}  // namespace twistfit::analysis
