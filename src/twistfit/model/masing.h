// twistfit/model/masing.h — unloading and reloading after turning points (Masing rule).
//
// After a turning point (beta*, M_e*) the elastic moment follows
//   M_e(beta) = M_e* - 2 M_load((beta* - beta)/2)
// (../shared/docs/model.md: the change of traction solves the loading problem with 2 mu, and
// M_load(beta; 2 mu) = 2 M_load(beta/2; mu)). With several reversals the memory rule of
// Masing/Iwan applies: a branch that reaches the moment of an earlier, still open turning point
// continues on the branch that was interrupted there (the loop closes). The stick radius of a
// branch is the loading stick radius at (beta* - beta)/2 and 2 mu, i.e. c = a kp(|x - x*|/2);
// the viscous moment keeps the seed's form M_v = (eta omega/G) dM_e/dbeta on every branch.
// Units and domain as in torsion.h.
#pragma once

#include <span>
#include <vector>

#include "twistfit/model/torsion.h"

namespace twistfit::model {

// The memory rule alone (geometry, no parameters): for a history from rest at beta0 whose
// turning points are the points turns[0] < turns[1] < ... (indices of the extremes), the branch
// each point is on: -1 the virgin loading curve (M_load(beta - beta0)), else k, the branch from
// turning point turns[k] (M_e = M_e(turns[k]) + 2 M_load((beta - beta[turns[k]])/2)). A branch
// from the newest open turning point heads for the one before it (the first one for the mirror
// 2 beta0 - beta*, where it meets the virgin curve of the other sign); passing it closes the loop
// and the point continues on the branch that was interrupted there. The direction of the branch
// after turns[k] is opposite to the one before it; the first is the sign of beta[turns[0]] - beta0.
// PredictHistory and the fit (analysis/branches.h) both use this one rule.
std::vector<int> MasingOrigins(std::span<const double> beta, double beta0, std::span<const std::size_t> turns);

// Moment along a twist history beta[i] (with twist rate omega[i], normal force P constant),
// starting from the unloaded state at beta = 0. out.size() == beta.size() == omega.size().
void PredictHistory(const Params& p, double P, std::span<const double> beta,
                    std::span<const double> omega, Evaluator e, std::span<Moment> out);

// Elastic energy dissipated per closed cycle between -beta_amp and +beta_amp [J]: the area
// between the ascending and descending Masing branches,
//   W = mu P a beta0 (8 int_0^{x_A} f(u) du - 4 x_A f(x_A)),   beta0 = mu P/(G a^2), x_A = beta_amp/beta0.
// Small amplitude: f = (16/3)(x - 4 x^2 + ...) (f''(0) = -128/3) gives W -> (256/9) mu P a beta0 x_A^3,
// the cube law of Mindlin/Deresiewicz (energy ~ moment amplitude cubed). The viscous part is excluded.
double LoopDissipation(const Params& p, double P, double beta_amp, Evaluator e = kDefaultEvaluator);

}  // namespace twistfit::model
