// twistfit/fit/fit_json.h — FitResult as JSON.
//
// Keys (a superset of the `fit` keys of ../shared/docs/cli.md; never NaN: an absent quantity is absent):
//   status, message, warnings, n, p, dof, sse, s2, sigma, r2?, log_likelihood, aicc?, bic,
//   confidence_level, interval_dof, t_quantile, t_quantile_one_sided,
//   parameters: {NAME: {value, stderr?, ci95? [lo, hi] (named ci95 whatever the level; the level
//                is "confidence_level"), ci_one_sided?, ci_method, status, bound?, start,
//                bootstrap_sd?, profile_failure? {reason, stopped_at?}, note?}},   (in Problem order
//                with ToOrderedJson)
//   residuals: {durbin_watson, lag1_autocorrelation, autocorrelated, effective_n, correction,
//               covariance_inflation, block_length?},
//   identifiability: {singular_values, order, condition_number (null when infinite), rank,
//                     null_directions: [{singular_value, parameters: {NAME: component}}]},
//   covariance: {order: [NAME...], matrix: [[...]...]} (when available),
//   solver: {termination, message, iterations, starts, starts_agreeing, prior_passes,
//            initial_objective, gradient_max_norm}.
// Residual values are not written (the CLI can add them).
#pragma once

#include <nlohmann/json.hpp>

#include "twistfit/fit/least_squares.h"

namespace twistfit::fit {

nlohmann::json ToJson(const FitResult& result);
// The same, with the keys in the order listed above.
nlohmann::ordered_json ToOrderedJson(const FitResult& result);
// ToOrderedJson's "residuals", "identifiability" and "solver" objects alone, the same bytes: for a
// report that carries those three and writes the rest itself (analysis/torsion_json.cc).
nlohmann::ordered_json ResidualsJson(const FitResult& result);
nlohmann::ordered_json IdentifiabilityJson(const FitResult& result);
nlohmann::ordered_json SolverJson(const FitResult& result);

}  // namespace twistfit::fit
