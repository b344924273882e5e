// apps/twistfit/fit_report.h — the human-readable side of `fit`: the table (the plot: fit_plot.h).
#pragma once

#include <string>
#include <vector>

#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::cli {

// Value, interval, unit and status per parameter; derived quantities; the model chosen and why;
// goodness of fit and residual diagnostics; warnings.
std::string FitReportTable(const analysis::TorsionFitResult& r, const std::vector<analysis::TorsionTest>& tests);

}  // namespace twistfit::cli
