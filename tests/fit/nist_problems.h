// tests/fit/nist_problems.h — the NIST StRD nonlinear regression problems as fit::Problem.
//
// Reader for the files as NIST distributes them (CRLF, trailing spaces; layout and traps in
// ../shared/nist/README.md). Residuals are r_i = y_i - f(x_i; b) (Nelson: log(y_i) - f, trap 2)
// with the exact Jacobian from forward-mode automatic differentiation (ceres::Jet), so the
// engine sees an analytic Jacobian without 27 hand-written derivative sets.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "twistfit/fit/least_squares.h"

namespace twistfit::fit::nist {

struct NistProblem {
  std::string name;  // file stem, e.g. "Misra1a"
  int p = 0;         // parameters
  int n = 0;         // observations
  std::vector<double> start1, start2;
  std::vector<double> certified, certified_sd;
  double certified_rss = 0;
  double certified_rsd = 0;
  int file_dof = 0;  // as printed (Rat43's is wrong, trap 1): do not use
  std::vector<double> y;
  std::vector<std::vector<double>> x;  // n rows of 1 (Nelson: 2) predictors
  // The same data in long double, parsed from the decimal text: residuals are evaluated in
  // long double and rounded once, because Lanczos1's residuals (~8e-14) are only ~100 ulp of y
  // and double rounding of y and x alone would move its RSS by ~0.2 % (trap 3).
  std::vector<long double> y_ld;
  std::vector<std::vector<long double>> x_ld;
};

// The 27 problem names, in NIST's order of difficulty.
const std::vector<std::string>& ProblemNames();

// Reads `dir/NAME.dat`; nullopt with *error set ("path:line: what") when it cannot.
std::optional<NistProblem> ReadProblem(const std::string& dir, const std::string& name,
                                       std::string* error);

// The problem as a fit::Problem from start 1 or 2 (observations set for R^2).
Problem MakeProblem(const NistProblem& np, int start);

// Log relative error of x against the certified value c: -log10(|x - c| / |c|), capped at 11
// (certified values carry 11 significant digits, trap 6); 0 for a non-finite x.
double Lre(double x, double c);

}  // namespace twistfit::fit::nist
