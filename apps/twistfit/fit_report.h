// apps/twistfit/fit_report.h — the human-readable side of `fit`: the table (the plot: fit_plot.h).
#pragma once

#include <string>
#include <vector>

#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::cli {

// Value, interval, relative standard uncertainty (100 se/|value| %), unit and status per
// parameter; derived quantities; the correlation matrix of the free parameters; the model chosen
// and why; goodness of fit and residual diagnostics; the bootstrap replicate count (from `o`)
// when bootstrap intervals were computed; warnings.
std::string FitReportTable(const analysis::TorsionFitResult& r, const std::vector<analysis::TorsionTest>& tests,
                           const analysis::TorsionFitOptions& o);

}  // namespace twistfit::cli
