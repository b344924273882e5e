// apps/twistfit/fit_plot.h — the `fit --plot` figure (gnuplot).
#pragma once

#include <string>

#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::cli {

// Data, fitted curve and residuals drawn by gnuplot into an SVG, written atomically.
// Throws std::runtime_error when gnuplot is missing or fails.
void WriteFitPlot(const std::string& svg_path, const analysis::TorsionFitResult& r);

}  // namespace twistfit::cli
