// twistfit/analysis/torsion_report.h — what the `fit` report adds to the result (../shared/docs/cli.md,
// "fit"): the correlation of the free parameters, the effective options and, per test, where
// the data came from (provenance). Pure functions of their arguments.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::analysis {

// rho_ij = C_ij / sqrt(C_ii C_jj) over the parameters with a positive, finite variance C_jj (the
// free and prior ones: fixed, at-bound and not-identifiable parameters have zero rows in the
// engine's covariance and are left out). `matrix` is row-major, names.size()^2; both are empty
// when the fit has no covariance.
struct Correlation {
  std::vector<std::string> names;
  std::vector<double> matrix;
};
Correlation FreeParameterCorrelation(const fit::FitResult& r);

// The options the fit ran with, defaults filled in (SI):
//   {"model", "evaluator" ("auto" = fast, or the series where adequate), "ci", "level",
//    "bootstrap_replicates", "bootstrap_resampling", "starts", "seed",
//    "parameters": {NAME: {"fixed"} | {"lower", "upper", "start"?}}, "a_prior"? {"mean", "sd"},
//    "a_bounds"? [lo, hi], "hertz"? {"R", "nu" | "Estar"}, "per_test": [NAME...]}
nlohmann::ordered_json OptionsJson(const TorsionFitOptions& o);

// One entry per test, in fit order: {"file", "step": {"index", "name"}, "branch",
// "points_fitted", "P_N": {"source", "value" | "range"}, "omega_rad_s": {"source", "value" |
// "range"}}. P and omega are taken over the fitted branch (rows first..last of the result's
// branch, finite values); "value" when constant there, else "range" [min, max] and "mean". Sources:
// P "channel" | "option"; omega "channel" | "derived" | "none" (0, a static ramp).
nlohmann::ordered_json TestsJson(const std::vector<TorsionTest>& tests, const TorsionFitResult& r);

// The full report: ToJson(r, files) with "twistfit_version" after "schema", "bootstrap"
// {"replicates", "resampling"} when bootstrap intervals were computed, then "options" and "tests".
nlohmann::ordered_json ReportJson(const TorsionFitResult& r, const std::vector<std::string>& files,
                                  const std::vector<TorsionTest>& tests, const TorsionFitOptions& o,
                                  const std::string& version);

}  // namespace twistfit::analysis
