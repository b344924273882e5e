// Synthetic torsion tests made with the exact model and known truth (seeded noise).
#pragma once

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/model/masing.h"
#include "twistfit/model/torsion.h"

namespace twistfit::testing {

inline const model::Params kTruth{0.27, 3.42e6, 6658.0, 5e-3};  // seed Fig. 3 (docs/model.md)
inline constexpr double kP = 20.05;

// Constant-rate ramp from rest: beta = omega t, n points up to beta_max.
inline analysis::TorsionTest Ramp(const model::Params& p, double omega, double beta_max, int n, double sigma,
                                  unsigned seed, double P = kP) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  analysis::TorsionTest t;
  t.source = "synthetic ramp";
  for (int i = 0; i < n; ++i) {
    const double beta = beta_max * i / (n - 1);
    t.beta_rad.push_back(beta);
    t.omega_rad_s.push_back(omega);
    t.P_N.push_back(P);
    t.time_s.push_back(omega > 0 ? beta / omega : i);
    t.torque_Nm.push_back(model::TwistMoment(p, P, beta, omega, model::Evaluator::kExact).total + sigma * noise(rng));
  }
  return t;
}

// Quarter period of a sinusoidal twist beta = A sin(2 pi f t): omega falls from 2 pi f A to 0.
inline analysis::TorsionTest QuarterPeriod(const model::Params& p, double A, double freq, int n, double sigma,
                                           unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  analysis::TorsionTest t;
  t.source = "synthetic oscillation";
  const double w = 2 * std::numbers::pi * freq;
  for (int i = 0; i < n; ++i) {
    const double time = 0.25 / freq * i / (n - 1);
    const double beta = A * std::sin(w * time), omega = A * w * std::cos(w * time);
    t.time_s.push_back(time);
    t.beta_rad.push_back(beta);
    t.omega_rad_s.push_back(omega);
    t.P_N.push_back(kP);
    t.torque_Nm.push_back(model::TwistMoment(p, kP, beta, omega, model::Evaluator::kExact).total + sigma * noise(rng));
  }
  return t;
}

}  // namespace twistfit::testing
