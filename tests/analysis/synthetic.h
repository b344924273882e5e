// Synthetic torsion tests made with the exact model and known truth (seeded noise): the test
// suite's, the benchmarks' (bench/) and the studies' (apps/studies) generator.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <numbers>
#include <random>
#include <vector>

#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/io/internal.h"  // io::DeriveVelocity: the readers' derivation of a missing velocity
#include "twistfit/model/masing.h"
#include "twistfit/model/torsion.h"

namespace twistfit::testing {

inline const model::Params kTruth{0.27, 3.42e6, 6658.0, 5e-3};  // seed Fig. 3 (../shared/docs/model.md)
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

// =============================================================================================
// Scenes for the stability map (issue 8) and its regression tests. Everything is SI: twist [rad],
// twist rate [rad/s], torque [N.m], normal force [N], time [s]. Every generator is deterministic:
// the noise comes from std::mt19937_64 seeded with Scene::seed only (std::normal_distribution is
// libstdc++'s, so the same seed gives the same data with the same standard library), and the
// model moment from the exact evaluator (model::Evaluator::kExact).
//
// A scene is a twist history (time, beta, omega) plus a Scene (truth, load, noise, offsets):
//   Synthesize(history, scene) -> TorsionTest
// The moment along a history follows the Masing rule with the memory rule of ../shared/docs/model.md
// (model::PredictHistory): virgin loading from rest, unloading/reloading from every turning point,
// loops that close continue on the branch they interrupted.
// =============================================================================================

// Full-slip (plateau) torque 3 pi mu P a/16 [N.m] (15.9 mN m for the seed's Fig. 3).
inline double Plateau(const model::Params& p = kTruth, double P = kP) { return model::FullSlipTorque(p.mu, P, p.a); }

// The twist of dimensionless twist x = 1: beta = mu P/(G a^2) [rad] (0.063 rad for Fig. 3).
// "Reach into slip" x_max: the data end at beta = x_max * TwistScale() (x ~ 3.3 is full slip,
// x <= 0.01 barely leaves stick).
inline double TwistScale(const model::Params& p = kTruth, double P = kP) { return p.mu * P / (p.G * p.a * p.a); }

// Noise e_0..e_{n-1} with marginal sd sigma: i.i.d. Gaussian (rho = 0) or stationary AR(1)
// e_i = rho e_{i-1} + sqrt(1 - rho^2) sigma z_i (the coverage study's model).
inline std::vector<double> NoiseSeries(std::mt19937_64& rng, std::size_t n, double sigma, double rho = 0) {
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<double> e(n);
  const double innovation = sigma * std::sqrt(1 - rho * rho);
  double prev = sigma * z(rng);
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) prev = rho * prev + innovation * z(rng);
    e[i] = prev;
  }
  return e;
}

// A twist history: time [s], twist [rad] and twist rate [rad/s] at each point.
struct History {
  std::vector<double> time_s, beta_rad, omega_rad_s;
  std::size_t size() const { return beta_rad.size(); }
  void Add(double t, double b, double w) {
    time_s.push_back(t);
    beta_rad.push_back(b);
    omega_rad_s.push_back(w);
  }
};

// Constant-rate ramp from rest, beta = omega t, n points from 0 to beta_max. omega = 0 is a
// static ramp (the rate is 0 and the time stamps are 1 s apart).
inline History RampHistory(double omega, double beta_max, int n) {
  History h;
  for (int i = 0; i < n; ++i) {
    const double beta = beta_max * i / (n - 1);
    h.Add(omega > 0 ? beta / omega : i, beta, omega);
  }
  return h;
}

// beta = A sin(2 pi f t) for t from t0 to t1 (in periods 1/f), n points evenly in time:
// [0, 0.25] is a quarter oscillation (loading from rest to A), [0, 3] three full cycles.
inline History SineHistory(double A, double freq, double t0_periods, double t1_periods, int n) {
  History h;
  const double w = 2 * std::numbers::pi * freq;
  for (int i = 0; i < n; ++i) {
    const double t = (t0_periods + (t1_periods - t0_periods) * i / (n - 1)) / freq;
    h.Add(t, A * std::sin(w * t), A * w * std::cos(w * t));
  }
  return h;
}

// Piecewise-linear twist path 0 -> turns[0] -> turns[1] -> ... at constant |omega| = rate
// [rad/s], n points evenly in time (first at 0, last at the final turn). E.g. {A, -A, A}: a full
// cycle; {A, A/3, 2A}: a back-step, then reloading past the earlier maximum (the memory rule).
inline History PiecewiseHistory(const std::vector<double>& turns, double rate, int n) {
  std::vector<double> knots{0.0};
  knots.insert(knots.end(), turns.begin(), turns.end());
  std::vector<double> t_knot{0.0};
  for (std::size_t k = 1; k < knots.size(); ++k) t_knot.push_back(t_knot.back() + std::fabs(knots[k] - knots[k - 1]) / rate);
  History h;
  std::size_t seg = 1;
  for (int i = 0; i < n; ++i) {
    const double t = t_knot.back() * i / (n - 1);
    while (seg + 1 < knots.size() && t > t_knot[seg]) ++seg;
    const double dir = knots[seg] >= knots[seg - 1] ? 1.0 : -1.0;
    h.Add(t, knots[seg - 1] + dir * rate * (t - t_knot[seg - 1]), dir * rate);
  }
  return h;
}

// The truth, the load and what goes wrong in the lab.
struct Scene {
  model::Params truth = kTruth;
  double P = kP;               // true normal force at the first point [N]
  double sigma = 0;            // noise sd [N.m] (e.g. 0.015 * Plateau())
  double rho = 0;              // AR(1) coefficient of the noise (0: i.i.d.)
  double torque_offset = 0;    // added to every recorded torque: rheometer zero offset [N.m]
  double P_drift = 0;          // true P changes linearly with the point index to P (1 + P_drift) at the end
  double P_channel_factor = 1; // recorded normal-force channel = factor * true P (-1: compression-sign convention)
  // Points recorded at rest before the twist starts (beta = the first twist, omega = 0, spaced
  // like the first two points of the history): what a rheometer logs before the motion, and the
  // only part of a constant-rate test that shows the torque zero offset apart from the viscous
  // jump (torsion_fit.h). 0: the record starts with the motion.
  int rest_points = 0;
  unsigned seed = 1;
};

// Data of a history. With constant P the moment is model::PredictHistory (Masing with memory).
// With P_drift != 0 the history must be monotone loading from beta = 0 and the moment is the
// loading curve at each point's own P (quasi-static: TwistMoment(P_i); the incremental
// Mindlin-Deresiewicz history is outside the model, ../shared/docs/model.md) — the data a constant-P fit
// cannot describe unless it uses the channel point by point.
// Rows [keep_from, n) are returned (keep_from > 0: the recording starts later, e.g. at a turning
// point); the noise is drawn for the kept rows only.
inline analysis::TorsionTest Synthesize(const History& motion, const Scene& s, const std::string& source = "synthetic",
                                        std::size_t keep_from = 0) {
  History h;
  if (s.rest_points > 0 && keep_from == 0 && motion.size() > 1) {  // the rest before the motion
    const double dt = motion.time_s[1] - motion.time_s[0];
    for (int k = s.rest_points; k > 0; --k) h.Add(motion.time_s[0] - k * dt, motion.beta_rad[0], 0.0);
  }
  for (std::size_t i = 0; i < motion.size(); ++i) h.Add(motion.time_s[i], motion.beta_rad[i], motion.omega_rad_s[i]);
  const std::size_t n = h.size();
  std::vector<double> P(n, s.P);
  for (std::size_t i = 0; i < n && n > 1; ++i) P[i] = s.P * (1 + s.P_drift * static_cast<double>(i) / static_cast<double>(n - 1));
  std::vector<model::Moment> m(n);
  if (s.P_drift == 0) {
    model::PredictHistory(s.truth, s.P, h.beta_rad, h.omega_rad_s, model::Evaluator::kExact, m);
  } else {
    for (std::size_t i = 0; i < n; ++i) m[i] = model::TwistMoment(s.truth, P[i], h.beta_rad[i], h.omega_rad_s[i], model::Evaluator::kExact);
  }
  std::mt19937_64 rng(s.seed);
  const auto e = NoiseSeries(rng, n - std::min(n, keep_from), s.sigma, s.rho);
  analysis::TorsionTest t;
  t.source = source;
  for (std::size_t i = keep_from; i < n; ++i) {
    t.time_s.push_back(h.time_s[i]);
    t.beta_rad.push_back(h.beta_rad[i]);
    t.omega_rad_s.push_back(h.omega_rad_s[i]);
    t.P_N.push_back(s.P_channel_factor * P[i]);
    t.torque_Nm.push_back(m[i].total + s.torque_offset + e[i - keep_from]);
  }
  return t;
}

// ---- The scenes of the map -------------------------------------------------------------------

// Constant-rate ramp from rest to dimensionless twist x_max (omega: viscous share; the viscous
// jump at the start is M_v(0) = (16/3) eta omega a^3, about the plateau at omega = 3.6 rad/s).
inline analysis::TorsionTest RampScene(const Scene& s, double x_max, double omega, int n) {
  return Synthesize(RampHistory(omega, x_max * TwistScale(s.truth, s.P), n), s, "synthetic ramp");
}

// Quarter oscillation beta = A sin(2 pi f t), A = x_max * TwistScale, t = 0..1/(4f).
inline analysis::TorsionTest QuarterScene(const Scene& s, double x_max, double freq, int n) {
  return Synthesize(SineHistory(x_max * TwistScale(s.truth, s.P), freq, 0, 0.25, n), s, "synthetic oscillation");
}

// `cycles` full cycles of beta = A sin(2 pi f t) from rest (loading to A, unloading to -A,
// reloading, ...), n points in all: the loading branch, then Masing branches from each turn.
inline analysis::TorsionTest CyclesScene(const Scene& s, double x_max, double freq, double cycles, int n) {
  return Synthesize(SineHistory(x_max * TwistScale(s.truth, s.P), freq, 0, cycles, n), s, "synthetic cycles");
}

// An unloading branch alone: the sample was loaded to beta* = x_star * TwistScale along a quarter
// oscillation (not recorded), and the recording starts at the turning point: n points of the
// following half period (beta* -> -beta*, omega 0 -> -2 pi f A -> 0), Masing from (beta*, M*).
inline analysis::TorsionTest UnloadingScene(const Scene& s, double x_star, double freq, int n) {
  // Loading on a quarter period with the same time step (n - 1 intervals per half period).
  const int n_load = (n - 1) / 2 + 1;
  History h = SineHistory(x_star * TwistScale(s.truth, s.P), freq, 0, 0.25, n_load);
  const History u = SineHistory(x_star * TwistScale(s.truth, s.P), freq, 0.25, 0.75, n);
  for (std::size_t i = 1; i < u.size(); ++i) h.Add(u.time_s[i], u.beta_rad[i], u.omega_rad_s[i]);
  return Synthesize(h, s, "synthetic unloading", static_cast<std::size_t>(n_load - 1));
}

// ---- What goes wrong in the file (applied to a test) ------------------------------------------

// No velocity column: omega re-derived from time and twist exactly as the readers do
// (io::DeriveVelocity, the 5-point least-squares slope of reader.h).
inline analysis::TorsionTest WithoutVelocity(analysis::TorsionTest t) {
  t.omega_rad_s = io::DeriveVelocity(t.time_s, t.beta_rad);
  return t;
}

// The clock runs backwards: the rows stay in the order measured, the time stamps are reversed
// (t_i := t_{n-1-i}); with `derive_velocity` (no velocity column) omega is then derived from them
// and has the wrong sign.
inline analysis::TorsionTest ReversedTimeStamps(analysis::TorsionTest t, bool derive_velocity = true) {
  std::reverse(t.time_s.begin(), t.time_s.end());
  return derive_velocity ? WithoutVelocity(std::move(t)) : t;
}

// The file lists the rows last first (time stamps decreasing down the file, each row intact).
inline analysis::TorsionTest ReversedRows(analysis::TorsionTest t) {
  for (auto* v : {&t.time_s, &t.beta_rad, &t.torque_Nm, &t.omega_rad_s, &t.P_N}) std::reverse(v->begin(), v->end());
  return t;
}

// Every `every`-th row is written twice (a logger that repeats a sample).
inline analysis::TorsionTest DuplicateRows(const analysis::TorsionTest& t, std::size_t every) {
  analysis::TorsionTest d;
  d.source = t.source;
  for (std::size_t i = 0; i < t.beta_rad.size(); ++i)
    for (int k = 0; k < (i % every == 0 ? 2 : 1); ++k) {
      d.time_s.push_back(t.time_s[i]);
      d.beta_rad.push_back(t.beta_rad[i]);
      d.torque_Nm.push_back(t.torque_Nm[i]);
      d.omega_rad_s.push_back(t.omega_rad_s[i]);
      d.P_N.push_back(t.P_N[i]);
    }
  return d;
}

// --P VALUE: what analysis::TestFromStep does with P_override (the stated load replaces the
// channel at every point).
inline analysis::TorsionTest WithStatedP(analysis::TorsionTest t, double P_stated) {
  t.P_N.assign(t.beta_rad.size(), P_stated);
  return t;
}

// ---- Wrong physics: torque laws the model does not describe ------------------------------------
enum class Physics {
  kCoulombStep,  // rigid-plastic friction: M = M_max at every point with beta > 0 (a step at the start)
  kStickSlip,    // sawtooth: S0 beta up to M_max, then 6 teeth, each rising linearly from 0.6 M_max to M_max, then a drop
  kBilinear,     // elastic-perfectly plastic: M = min(S0 beta, M_max) (a sharp corner at beta = M_max/S0)
  kHardening,    // the loading curve plus a linear rise: M_e(beta) + 0.5 M_max beta/beta_max (no plateau)
  kPureNoise,    // no contact: the torque is the noise alone (sd Scene::sigma)
  kCreepStep,    // creep: torque held at 0.6 M_max, the twist creeps beta = beta_inf (1 - exp(-t/1 s)), t = 0..5 s
};
inline const char* ToString(Physics k) {
  switch (k) {
    case Physics::kCoulombStep: return "Coulomb step";
    case Physics::kStickSlip: return "stick-slip sawtooth";
    case Physics::kBilinear: return "bilinear elastic-plastic";
    case Physics::kHardening: return "hardening";
    case Physics::kPureNoise: return "pure noise";
    default: return "creep step";
  }
}

// n points of a static-rate ramp (omega = 0.05 rad/s) to x_max = 3 (the creep step: its own
// history, beta_inf = TwistScale), with M_max = Plateau(truth, P), S0 = 16 G a^3/3 of Scene::truth;
// Scene noise, offset and P channel as in Synthesize (P constant).
inline analysis::TorsionTest WrongPhysicsScene(Physics kind, const Scene& s, int n) {
  const double Mmax = Plateau(s.truth, s.P), S0 = model::InitialStiffness(s.truth.G, s.truth.a);
  const double beta_max = 3 * TwistScale(s.truth, s.P);
  History h;
  if (kind == Physics::kCreepStep) {
    for (int i = 0; i < n; ++i) {
      const double t = 5.0 * i / (n - 1), b_inf = TwistScale(s.truth, s.P);
      h.Add(t, b_inf * (1 - std::exp(-t)), b_inf * std::exp(-t));
    }
  } else {
    h = RampHistory(0.05, beta_max, n);
  }
  std::mt19937_64 rng(s.seed);
  const auto e = NoiseSeries(rng, h.size(), s.sigma, s.rho);
  analysis::TorsionTest t;
  t.source = std::string("synthetic ") + ToString(kind);
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double b = h.beta_rad[i];
    double M = 0;
    switch (kind) {
      case Physics::kCoulombStep: M = b > 0 ? Mmax : 0; break;
      case Physics::kStickSlip: {
        // Teeth much longer than the point spacing (50 points each at n = 300), so that the
        // sawtooth is a shape of the data, not a scatter that looks like noise.
        const double first = Mmax / S0;              // the first rise starts from 0
        const double tooth = (beta_max - first) / 6;  // twist of one tooth
        M = b < first ? S0 * b : 0.6 * Mmax + 0.4 * Mmax * std::fmod(b - first, tooth) / tooth;
        break;
      }
      case Physics::kBilinear: M = std::min(S0 * b, Mmax); break;
      case Physics::kHardening:
        M = model::TwistMoment(s.truth, s.P, b, 0, model::Evaluator::kExact).elastic + 0.5 * Mmax * b / beta_max;
        break;
      case Physics::kPureNoise: M = 0; break;
      case Physics::kCreepStep: M = 0.6 * Mmax; break;
    }
    t.time_s.push_back(h.time_s[i]);
    t.beta_rad.push_back(b);
    t.omega_rad_s.push_back(h.omega_rad_s[i]);
    t.P_N.push_back(s.P_channel_factor * s.P);
    t.torque_Nm.push_back(M + s.torque_offset + e[i]);
  }
  return t;
}

}  // namespace twistfit::testing
