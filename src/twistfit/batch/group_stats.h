// twistfit/batch/group_stats.h — statistics of one quantity across the samples of a group.
//
// Input: per sample an estimate y_i and, when the fit gave one, its standard error s_i.
// Descriptive (all k samples with a value):
//   mean = sum y_i / k;  sd = sqrt(sum (y_i - mean)^2 / (k - 1));
//   95 % interval of the mean: mean -/+ t_{k-1, 0.975} sd / sqrt(k)   (k >= 2).
// Random effects, DerSimonian & Laird (1986), over the m samples with s_i > 0 (m >= 2):
//   model y_i = theta + u_i + e_i, u_i ~ N(0, tau^2) the between-fruit spread,
//   e_i ~ N(0, s_i^2) the measurement error of sample i;
//   w_i = 1/s_i^2, ybar_w = sum w_i y_i / sum w_i, Q = sum w_i (y_i - ybar_w)^2,
//   C = sum w_i - sum w_i^2 / sum w_i, tau^2 = max(0, (Q - (m - 1)) / C);
//   w*_i = 1/(s_i^2 + tau^2), theta = sum w*_i y_i / sum w*_i, se(theta) = 1/sqrt(sum w*_i);
//   interval of theta: theta -/+ t_{m-1, 0.975} se(theta) (t rather than z: few fruit);
//   I^2 = max(0, (Q - (m - 1)) / Q): the share of the spread that is between fruit;
//   prediction interval for a new fruit (Higgins, Thompson & Spiegelhalter 2009, m >= 3):
//   theta -/+ t_{m-2, 0.975} sqrt(tau^2 + se(theta)^2).
// tau (= sqrt(tau^2)) is what a DEM user samples per particle; sd mixes it with the
// measurement error. Streaming: Add() keeps only sums (two passes: Add all, then
// AddSecondPass all, for the random-effects weights), so memory does not grow with k.
#pragma once

#include <cstddef>
#include <optional>

namespace twistfit::batch {

struct GroupStatistics {
  std::size_t n = 0;     // samples with a value
  std::size_t n_se = 0;  // ... and a standard error (the random-effects estimate uses these)
  std::optional<double> mean, sd, ci_lo, ci_hi;
  std::optional<double> re_mean, re_se, re_ci_lo, re_ci_hi, tau, Q, I2, pi_lo, pi_hi;
};

class GroupAccumulator {
 public:
  void Add(double y, std::optional<double> se);            // first pass
  void AddSecondPass(double y, std::optional<double> se);  // second pass: the same values again
  bool needs_second_pass() const;                          // a random-effects estimate is possible
  GroupStatistics Finish() const;

 private:
  double Tau2() const;
  // first pass: Welford for the mean and sd; sums of w, w y, w y^2, w^2 about a shift y0
  std::size_t n_ = 0, m_ = 0;
  double mean_ = 0, m2_ = 0;
  double y0_ = 0, sw_ = 0, swy_ = 0, swyy_ = 0, sww_ = 0;
  bool have_y0_ = false;
  // second pass
  double sws_ = 0, swsy_ = 0;
};

}  // namespace twistfit::batch
