// apps/twistfit/fit_plot.h — the `fit --plot` figure (gnuplot).
//
// What a person sees (one look should tell a good fit from a bad one):
//   - a title with the model and the status (green when ok, red otherwise), clear of the frames;
//   - left, torque against twist: each test its own colour, data as points and its fitted curve
//     drawn in twist order per branch, a legend naming the tests; below it the residuals against
//     twist with the +/-2 sigma band, on the same x axis (the two panels share their margins);
//   - right, the same against time (the whole test, points outside the fitted branch in grey), so
//     that steps and oscillations show what was fitted and where the misfit sits in time;
//   - a caption: the file(s), the key parameters with their intervals (or why they have none),
//     sigma, R^2, the lag-1 autocorrelation of the residuals, n, and the number of warnings.
// Torque in mN.m, G in MPa, a in mm; the parameter names are those of the table.
#pragma once

#include <string>
#include <vector>

#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::cli {

// What is drawn, taken from the result and the tests (so that the drawing does not depend on
// how the analysis stores its arrays).
struct PlotBranch {
  std::vector<double> beta, torque, fitted, time;  // fitted points (time empty when unknown)
};
struct PlotSeries {
  std::string label;                 // the legend: file name (and step when a file gives several)
  std::vector<PlotBranch> branches;  // in time order
  std::vector<double> all_time, all_torque;  // the whole test, for the time view
};
struct FitPlot {
  std::string title;
  bool ok = false;                    // status ok: the title's colour
  std::vector<std::string> caption;   // lines
  std::vector<PlotSeries> series;     // one per test
  double sigma_mNm = 0;               // residual standard deviation (the band is +/-2 sigma)
  bool time_known = true;             // else the time view is against the point number
};

FitPlot MakeFitPlot(const analysis::TorsionFitResult& r, const std::vector<analysis::TorsionTest>& tests);

// The gnuplot script (data inline as datablocks) that draws `p` into `output`: pngcairo when the
// name ends in .png, else SVG.
std::string FitPlotScript(const FitPlot& p, const std::string& output);

// Draws the figure into `path` (written to a temporary file, then renamed).
// Throws std::runtime_error when gnuplot is missing or fails.
void WriteFitPlot(const std::string& path, const analysis::TorsionFitResult& r,
                  const std::vector<analysis::TorsionTest>& tests);

}  // namespace twistfit::cli
