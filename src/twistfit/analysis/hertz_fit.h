// twistfit/analysis/hertz_fit.h — what a fit under `--hertz` (HertzTie, torsion_fit.h) can say
// about the contact radius, and what it cannot say about mu and G. Internal to the fit:
// FitTorsion calls JudgeHertz once, after everything else has judged the result.
//
// E* GIVEN (`--hertz R=..,Estar=..`): a is not fitted but follows from the load,
//   a = (3 P R_rel/(4 E*))^(1/3)            (Johnson 1985, Contact Mechanics, Eq. 4.22),
//   reported at P = the mean normal force over the fitted points (all tests together) as
//   TorsionFitResult::hertz_a (JSON `parameters.a` with status "derived", table row `a`).
//   Interval: delta method, da/dP = a/(3 P): se(a) = a se(P)/(3 P) with se(P) = sd(P_i)/sqrt(n)
//   the standard error of the mean load over the n fitted points; a -+ t se with t the fit's own
//   two-sided quantile (FitResult::t_quantile, as for the derived quantities of derived.h).
//   R and E* are treated as exact (`fit` takes no R_sd / Estar_sd: hertz_option.h); so is P when
//   it is constant (`--P`): then there is no interval, and the note says which inputs are exact.
//
// E* FROM G (`--hertz R=..,nu=..`): E* = 2 G/(1 - nu), so a^3 = 3 P R_rel (1 - nu)/(8 G) and
//   M = mu P a f(x) + eta omega a^3 f'(x) with x = G a^2 beta/(mu P) depends on the parameters
//   only through mu G^(-1/3) and eta/G: the family (mu l, G l^3, eta l^3) gives the same curve
//   for every l > 0, and the initial stiffness 16 G a^3/3 = 2 P R_rel (1 - nu) is fixed by the
//   tie, not fitted. Unless mu, G or (viscoelastic) eta is held (--fix), JudgeHertz
//   - removes the intervals of mu, G and eta (and of stiffness0, fixed by the tie), notes why,
//     and gives their range along the family within the bounds (TorsionFitResult::ranges);
//   - gives torque_max and time_constant (which do not move along the family) their delta-method
//     intervals from the covariance of the fit held at its G: c s^2 (J^T J)^-1 over the other
//     estimated parameters (the engine has no covariance rows for a null direction);
//   - warns with the numbers: the determined combination mu G^(-1/3), the ranges, the
//     correlation of mu and G and the smallest relative singular value of the scaled Jacobian
//     (when the engine has them), the stiffness the tie imposes; and what does separate mu and
//     G: a measured radius (--a with --a-sd) or E* from an independent compression test
//     (Estar=). A test that reaches full slip does not: its plateau gives mu a only;
//   - sets the status to not_identifiable where it was ok or at_bound (a bound then only stops
//     the solver somewhere along the family); poor_fit and worse stay.
#pragma once

#include <span>
#include <vector>

#include "twistfit/analysis/branches.h"
#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/analysis/torsion_problem.h"

namespace twistfit::analysis {

// a from Hertz with E* given, at the mean of the loads P [N] (see the top), with its interval.
DerivedQuantity HertzContactRadius(const HertzTie& h, std::span<const double> P, double t_quantile);

// The Hertz part of the verdict (see the top); nothing without o.hertz or without a solution.
// `layout`: the engine's parameter indices of the chosen fit (torsion_problem.h).
void JudgeHertz(const TorsionFitOptions& o, const std::vector<TestSeries>& branches, const Layout& layout,
                TorsionFitResult& out);

}  // namespace twistfit::analysis
