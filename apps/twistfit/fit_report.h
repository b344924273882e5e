// apps/twistfit/fit_report.h — the human-readable side of `fit`: a table and a plot.
#pragma once

#include <string>
#include <vector>

#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::cli {

// Value, interval, unit and status per parameter; derived quantities; the model chosen and why;
// goodness of fit and residual diagnostics; warnings.
std::string FitReportTable(const analysis::TorsionFitResult& r, const std::vector<analysis::TorsionTest>& tests);

// Data, fitted curve and residuals drawn by gnuplot into an SVG, written atomically.
// Throws std::runtime_error when gnuplot is missing or fails.
void WriteFitPlot(const std::string& svg_path, const analysis::TorsionFitResult& r);

}  // namespace twistfit::cli
