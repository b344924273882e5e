#include "twistfit/batch/group_stats.h"

#include <algorithm>
#include <cmath>

#include "twistfit/fit/least_squares.h"

namespace twistfit::batch {

void GroupAccumulator::Add(double y, std::optional<double> se) {
  ++n_;
  const double d = y - mean_;
  mean_ += d / double(n_);
  m2_ += d * (y - mean_);
  if (!se || !(*se > 0)) return;
  if (!have_y0_) y0_ = y, have_y0_ = true;  // shifted sums: Q without cancellation (G ~ 1e6 Pa)
  const double w = 1 / (*se * *se), z = y - y0_;
  ++m_;
  sw_ += w, swy_ += w * z, swyy_ += w * z * z, sww_ += w * w;
}

bool GroupAccumulator::needs_second_pass() const { return m_ >= 2; }

double GroupAccumulator::Tau2() const {
  const double Q = std::max(0.0, swyy_ - swy_ * swy_ / sw_);
  const double C = sw_ - sww_ / sw_;
  return C > 0 ? std::max(0.0, (Q - double(m_ - 1)) / C) : 0.0;
}

void GroupAccumulator::AddSecondPass(double y, std::optional<double> se) {
  if (!se || !(*se > 0) || m_ < 2) return;
  const double w = 1 / (*se * *se + Tau2());
  sws_ += w, swsy_ += w * (y - y0_);
}

GroupStatistics GroupAccumulator::Finish() const {
  GroupStatistics g;
  g.n = n_, g.n_se = m_;
  if (n_ >= 1) g.mean = mean_;
  if (n_ >= 2) {
    g.sd = std::sqrt(m2_ / double(n_ - 1));
    const double h = fit::StudentTQuantile(0.975, double(n_ - 1)) * *g.sd / std::sqrt(double(n_));
    g.ci_lo = mean_ - h, g.ci_hi = mean_ + h;
  }
  if (m_ >= 2 && sws_ > 0) {
    const double Q = std::max(0.0, swyy_ - swy_ * swy_ / sw_), tau2 = Tau2();
    g.Q = Q;
    g.I2 = Q > 0 ? std::max(0.0, (Q - double(m_ - 1)) / Q) : 0.0;
    g.tau = std::sqrt(tau2);
    g.re_mean = y0_ + swsy_ / sws_;
    g.re_se = 1 / std::sqrt(sws_);
    const double h = fit::StudentTQuantile(0.975, double(m_ - 1)) * *g.re_se;
    g.re_ci_lo = *g.re_mean - h, g.re_ci_hi = *g.re_mean + h;
    if (m_ >= 3) {
      const double hp = fit::StudentTQuantile(0.975, double(m_ - 2)) * std::sqrt(tau2 + *g.re_se * *g.re_se);
      g.pi_lo = *g.re_mean - hp, g.pi_hi = *g.re_mean + hp;
    }
  }
  return g;
}

}  // namespace twistfit::batch
