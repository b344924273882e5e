// SlipAnalysis (analysis/slip.h) on synthetic ramps from the exact model (model::TwistMoment,
// Evaluator::kExact) with a known mu. What each test protects is said above it. Truth: the
// seed's Fig. 3 (mu 0.27, G 3.42 MPa, eta 6658 Pa s, a 5 mm, P 20.05 N; twist scale
// mu P/(G a^2) = 0.063 rad, plateau 3 pi mu P a/16 = 15.95 mN.m).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "shared_data.h"
#include "synthetic.h"
#include "twistfit/analysis/slip.h"
#include "twistfit/analysis/slip_internal.h"
#include "twistfit/common/error.h"
#include "twistfit/fit/least_squares.h"
#include "twistfit/model/hertz.h"

namespace twistfit::analysis {
namespace {

using testing::kP;
using testing::kTruth;

constexpr double kPi = std::numbers::pi;
const double kPlateau = 3 * kPi / 16 * kTruth.mu * kP * kTruth.a;  // seed Eq. 13
const double kTwistScale = kTruth.mu * kP / (kTruth.G * kTruth.a * kTruth.a);

struct Ramp {
  model::Params p = kTruth;
  double P = kP, omega = 0.05, beta_max = 0.3;
  int n = 1000, rest = 30;         // points, of which `rest` at zero twist before the ramp
  double sigma = 0.02 * kPlateau;  // torque noise sd (stationary)
  double rho = 0;                  // AR(1) coefficient of the torque noise
  double P_sd = 0.01 * kP;         // scatter of the normal-force reading
  double offset = 0;               // torque zero offset [N.m]
  double static_excess = 0;        // stick-slip: mu_s = mu (1 + excess) until x_peak, then decay
  double x_peak = 1.0, decay_rad = 0.02;
  int sign = 1;                    // twist direction
  double P_sign = 1;               // -1: compression-sign force channel
  unsigned seed = 1;
};

// Torque of a stick-slip test: the loading curve with mu_s up to x_peak (in mu_s's scale), then
// an exponential fall to the kinetic plateau.
double StickSlipTorque(const Ramp& r, double beta) {
  model::Params ps = r.p;
  ps.mu = r.p.mu * (1 + r.static_excess);
  const double beta_peak = r.x_peak * ps.mu * r.P / (ps.G * ps.a * ps.a);
  if (beta <= beta_peak) return model::TwistMoment(ps, r.P, beta, r.omega, model::Evaluator::kExact).total;
  const double Mp = model::TwistMoment(ps, r.P, beta_peak, r.omega, model::Evaluator::kExact).total;
  const double Mk = model::TwistMoment(r.p, r.P, beta, r.omega, model::Evaluator::kExact).total;
  return Mk + (Mp - Mk) * std::exp(-(beta - beta_peak) / r.decay_rad);
}

TorsionTest Make(const Ramp& r) {
  std::mt19937_64 rng(r.seed);
  std::normal_distribution<double> z(0.0, 1.0);
  TorsionTest t;
  t.source = "synthetic#" + std::to_string(r.seed);
  double e = z(rng) * r.sigma;  // stationary AR(1)
  const double dt = r.beta_max / r.omega / (r.n - r.rest - 1);
  for (int i = 0; i < r.n; ++i) {
    const int k = i - r.rest;
    const double beta = k <= 0 ? 0.0 : r.beta_max * k / (r.n - r.rest - 1);
    const double omega = k < 0 ? 0.0 : r.omega;
    const double M = k < 0 ? 0.0
                     : r.static_excess > 0 ? StickSlipTorque(r, beta)
                                           : model::TwistMoment(r.p, r.P, beta, omega, model::Evaluator::kExact).total;
    t.time_s.push_back(i * dt);
    t.beta_rad.push_back(r.sign * beta);
    t.omega_rad_s.push_back(r.sign * omega);
    t.torque_Nm.push_back(r.sign * M + r.offset + e);
    t.P_N.push_back(r.P_sign * (r.P + r.P_sd * z(rng)));
    e = r.rho * e + std::sqrt(1 - r.rho * r.rho) * r.sigma * z(rng);
  }
  return t;
}

SlipOptions WithA(double a = kTruth.a, std::optional<double> a_sd = std::nullopt) {
  SlipOptions o;
  o.a = a;
  o.a_sd = a_sd;
  return o;
}

bool Covers(const SlipValue& v, double truth) { return v.has_interval && v.lo <= truth && truth <= v.hi; }

// Protects: the window, the offset and the plateau correction together give mu to 1 % from a
// ramp deep into slip with 2 % noise, 1 % scatter in P and a 0.5 mN.m (3 %) torque offset; the
// offset is found from the resting start; the intervals of mu, M and P cover.
TEST(Slip, DeepSlipRecoversMuAndOffset) {
  Ramp r;
  r.offset = 0.5e-3;
  const SlipResult s = SlipAnalysis({Make(r)}, WithA());
  ASSERT_EQ(s.status, "ok") << (s.warnings.empty() ? "" : s.warnings[0]);
  const SlipRepeat& q = s.repeats[0];
  EXPECT_NEAR(q.mu.value, kTruth.mu, 0.01 * kTruth.mu);
  EXPECT_TRUE(Covers(q.mu, kTruth.mu)) << q.mu.lo << " " << q.mu.hi;
  EXPECT_TRUE(Covers(q.torque_slip, kPlateau));
  EXPECT_TRUE(Covers(q.P, kP));
  EXPECT_EQ(q.torque_offset_source, "rest_start");
  EXPECT_NEAR(q.torque_offset.value, r.offset, 4 * q.torque_offset.sd);
  ASSERT_TRUE(q.window.has_value());
  EXPECT_TRUE(q.window->automatic);
  // The window starts where the exact curve is within 1e-3 of its plateau (x ~ 0.6) and runs
  // to the end of the ramp.
  EXPECT_NEAR(q.window->start_rad, slip::Model().x_window * kTwistScale, 0.15 * kTwistScale);
  EXPECT_DOUBLE_EQ(q.window->end_rad, r.beta_max);
  EXPECT_NEAR(q.twist_scale_rad, kTwistScale, 0.05 * kTwistScale);
  EXPECT_LT(q.window->stick_ratio_upper, slip::kMaxStickRatio);
  // 30 resting points against ~700 in the window: the offset's noise dominates.
  EXPECT_EQ(q.budget.dominant, "torque_offset");
  EXPECT_GT(q.budget.torque_offset, 5 * q.budget.torque);
}

// Protects: the constants of the window (the model's x at the levels and at the 1e-3 deficit)
// and the plateau fraction, against the 25-digit table ../shared/reference/master_curve.csv
// (mpmath) and the asymptote 3 pi/16 - f ~ 4 kp^3/(3 pi), kp ~ 4 exp(-1 - 4 pi x/3).
TEST(Slip, ModelConstantsAgreeWithTheReferenceTable) {
  const std::string path = std::string(TWISTFIT_SHARED_DIR) + "/reference/master_curve.csv";
  TWISTFIT_REQUIRE_SHARED(path, "the 25-digit master-curve table");
  std::ifstream in(path);
  std::string line;
  std::vector<double> xs, fs;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'k') continue;
    std::stringstream ss(line);
    std::string kp, x, f;
    std::getline(ss, kp, ','), std::getline(ss, x, ','), std::getline(ss, f, ',');
    xs.push_back(std::stod(x)), fs.push_back(std::stod(f));
  }
  const double finf = 3 * kPi / 16;
  int checked = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (xs[i] < 0.05 || xs[i] > 2.5) continue;
    const double deficit = 1 - fs[i] / finf;
    EXPECT_NEAR(1 - slip::PlateauFraction(xs[i]), deficit, 1e-9 * deficit + 1e-15) << "x = " << xs[i];
    ++checked;
  }
  EXPECT_GT(checked, 10);
  // x_level and x_window solve f(x) = L f(inf): bracket them in the table.
  auto bracketed = [&](double x, double frac) {
    for (std::size_t i = 1; i < xs.size(); ++i)
      if (fs[i - 1] < frac * finf && fs[i] >= frac * finf) return xs[i - 1] <= x && x <= xs[i];
    return false;
  };
  const auto& k = slip::Model();
  for (int l = 0; l < 3; ++l) EXPECT_TRUE(bracketed(k.x_level[l], k.levels[l])) << k.levels[l];
  EXPECT_TRUE(bracketed(k.x_window, 1 - slip::kWindowDeficit));
  for (double x : {1.5, 2.0}) {
    const double kp = 4 * std::exp(-1 - 4 * kPi * x / 3);
    const double asym = 4 * kp * kp * kp / (3 * kPi) / finf;
    EXPECT_NEAR(1 - slip::PlateauFraction(x), asym, 0.02 * asym) << x;
  }
}

// Protects: the twist scale found from the rise of a noise-free exact curve is mu P/(G a^2).
TEST(Slip, TwistScaleOfTheExactCurve) {
  Ramp r;
  r.sigma = 0, r.P_sd = 0, r.omega = 1e-9;  // (nearly) static: no viscous jump
  const SlipResult s = SlipAnalysis({Make(r)}, WithA());
  ASSERT_EQ(s.status, "ok");
  EXPECT_NEAR(s.repeats[0].twist_scale_rad, kTwistScale, 2e-3 * kTwistScale);
  // What is left of the approach is corrected with the estimated twist scale (error 1e-3 here).
  EXPECT_NEAR(s.repeats[0].mu.value, kTruth.mu, 1e-7 * kTruth.mu);
}

// Protects: intervals that cover at their level over seeded replicates, i.i.d. and with AR(1)
// noise (rho 0.8), with the offset's uncertainty in them: without the serial-correlation
// correction the AR(1) coverage falls to ~0.5. With i.i.d. noise every replicate has mu within
// 1 % (100 resting points: the offset's standard error is 0.2 % of the plateau).
TEST(Slip, IntervalsCoverOverSeededReplicates) {
  for (const double rho : {0.0, 0.8}) {
    int covered = 0, within1 = 0;
    const int reps = 200;
    for (int i = 0; i < reps; ++i) {
      Ramp r;
      r.n = 800, r.rest = 100, r.rho = rho, r.offset = 2e-4, r.seed = 1000 + static_cast<unsigned>(i);
      const SlipResult s = SlipAnalysis({Make(r)}, WithA());
      ASSERT_EQ(s.status, "ok") << "seed " << r.seed << ": " << (s.warnings.empty() ? "" : s.warnings.front()) << " rho " << rho;
      covered += Covers(s.repeats[0].mu, kTruth.mu);
      within1 += std::abs(s.repeats[0].mu.value / kTruth.mu - 1) < 0.01;
    }
    // 95 % nominal; 3 binomial standard errors (0.015 each) either side.
    EXPECT_GE(covered, 0.905 * reps) << "rho " << rho;
    EXPECT_LE(covered, 0.995 * reps) << "rho " << rho;
    if (rho == 0) {
      EXPECT_EQ(within1, reps);
    }
  }
}

// Protects: a torque-controlled ramp, where the torque rises linearly in time, the twist follows
// the exact curve inverted (running away as the torque nears the plateau), then slides at a
// constant rate: few points in full slip, spread over a wide twist; mu to 1 %.
TEST(Slip, TorqueRampWithRunaway) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> z(0.0, 1.0);
  const double sigma = 0.01 * kPlateau;
  TorsionTest t;
  t.source = "torque ramp";
  auto add = [&](double beta, double M) {
    t.time_s.push_back(static_cast<double>(t.time_s.size()) * 0.05);
    t.beta_rad.push_back(beta);
    t.omega_rad_s.push_back(0);
    t.torque_Nm.push_back(M + sigma * z(rng));
    t.P_N.push_back(kP + 0.01 * kP * z(rng));
  };
  for (int i = 0; i < 30; ++i) add(0, 0);
  auto x_of_fraction = [](double q) {  // f(x) = q 3 pi/16 on the exact curve
    double lo = 0, hi = 10;
    for (int k = 0; k < 100; ++k) {
      const double mid = 0.5 * (lo + hi);
      (model::EvaluateMaster(model::Evaluator::kExact, mid).f < q * model::kFullSlipF ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  const int rise = 400;
  for (int i = 1; i <= rise; ++i) {
    const double q = 0.9999 * i / rise;
    add(x_of_fraction(q) * kTwistScale, q * kPlateau);
  }
  const double b_end = t.beta_rad.back();
  for (int i = 1; i <= 60; ++i) {
    const double beta = b_end + (0.5 - b_end) * i / 60;
    add(beta, model::TwistMoment(kTruth, kP, beta, 0, model::Evaluator::kExact).total);
  }
  const SlipResult s = SlipAnalysis({t}, WithA());
  ASSERT_EQ(s.status, "ok") << (s.warnings.empty() ? "" : s.warnings.front());
  EXPECT_NEAR(s.repeats[0].mu.value, kTruth.mu, 0.01 * kTruth.mu);
  EXPECT_TRUE(Covers(s.repeats[0].mu, kTruth.mu));
  EXPECT_NEAR(s.repeats[0].twist_scale_rad, kTwistScale, 0.05 * kTwistScale);
}

// Protects: a ramp that stops short of slip (x = 0.3 at the end) is no_full_slip, with the
// labelled estimate from the loading curve (FitTorsion, exact model) near the truth.
TEST(Slip, RampThatStopsShortIsNoFullSlip) {
  Ramp r;
  r.beta_max = 0.3 * kTwistScale;
  const SlipResult s = SlipAnalysis({Make(r)}, WithA());
  EXPECT_EQ(s.status, "no_full_slip");
  ASSERT_FALSE(s.usable());
  const SlipRepeat& q = s.repeats[0];
  ASSERT_TRUE(q.extrapolated.has_value()) << (q.warnings.empty() ? "" : q.warnings.back());
  EXPECT_NE(q.extrapolated->note.find("extrapolated"), std::string::npos);
  EXPECT_NEAR(q.extrapolated->mu.value, kTruth.mu, 0.05 * kTruth.mu);
  EXPECT_TRUE(Covers(q.extrapolated->mu, kTruth.mu));
}

// Protects: ramps stopping at 0.45 .. 0.55 twist scales (the torque at 97-99 % of its plateau)
// are not taken for full slip.
TEST(Slip, NearlyFlatButNotSlippingIsNoFullSlip) {
  for (const double x_end : {0.45, 0.55}) {
    Ramp r;
    r.beta_max = x_end * kTwistScale;
    const SlipResult s = SlipAnalysis({Make(r)}, WithA());
    EXPECT_EQ(s.status, "no_full_slip") << x_end;
  }
}

// Protects: a stick-slip overshoot (static mu 15 % above kinetic) does not bias the kinetic mu;
// mu_static is reported from the peak; the window starts after the torque has settled.
TEST(Slip, StickSlipOvershootGivesKineticAndStaticMu) {
  Ramp r;
  r.static_excess = 0.15;
  const SlipResult s = SlipAnalysis({Make(r)}, WithA());
  ASSERT_EQ(s.status, "ok") << (s.warnings.empty() ? "" : s.warnings.back());
  const SlipRepeat& q = s.repeats[0];
  EXPECT_NEAR(q.mu.value, kTruth.mu, 0.01 * kTruth.mu);
  ASSERT_TRUE(q.mu_static.has_value());
  const double mu_s = kTruth.mu * 1.15 * slip::PlateauFraction(r.x_peak);
  EXPECT_NEAR(q.mu_static->value, mu_s, 0.02 * mu_s);
  const double beta_peak = r.x_peak * kTwistScale * 1.15;
  EXPECT_GT(q.window->start_rad, beta_peak + 3 * r.decay_rad);
}

// Protects: a from Hertz for a sphere on a plate (R_rel = R) and for two spheres (R_rel = R/2),
// the closed form a = (3 P R_rel/(4 E*))^(1/3) at the window's P (Johnson 1985, Eq. 4.22).
TEST(Slip, HertzSphereOnPlateAndSphereOnSphere) {
  const double R = 0.035, P = kP;
  for (const bool plate : {true, false}) {
    const double R_rel = plate ? R : R / 2;
    const double Estar = 3 * P * R_rel / (4 * std::pow(kTruth.a, 3));  // so that a = 5 mm
    Ramp r;
    SlipOptions o;
    o.hertz = SlipHertz{R, Estar, plate, 0, 0.1 * Estar};
    const SlipResult s = SlipAnalysis({Make(r)}, o);
    ASSERT_EQ(s.status, "ok");
    const SlipRepeat& q = s.repeats[0];
    EXPECT_EQ(q.a_source, "hertz");
    EXPECT_NEAR(q.a.value, std::cbrt(3 * q.P.value * R_rel / (4 * Estar)), 1e-15);
    EXPECT_NEAR(q.a.value, kTruth.a, 0.005 * kTruth.a);
    EXPECT_NEAR(q.mu.value, kTruth.mu, 0.01 * kTruth.mu);
    // E* known to 10 %: a to 10/3 %, which dominates mu's uncertainty.
    EXPECT_NEAR(q.a.sd / q.a.value, 0.1 / 3, 1e-12);
    EXPECT_EQ(q.budget.dominant, "a");
  }
}

// Protects: the propagation into mu's interval: with a exact and P from --P, mu's relative
// uncertainty is the torque's; with --a-sd it is the quadrature sum; shares sum to 1.
TEST(Slip, PropagationAndBudget) {
  Ramp r;
  r.P_sd = 0;
  SlipOptions o = WithA();
  o.P_from_option = true;
  const SlipRepeat q = SlipAnalysis({Make(r)}, o).repeats[0];
  EXPECT_NEAR(q.mu.sd / q.mu.value, q.torque_slip.sd / q.torque_slip.value, 1e-12);
  const SlipRepeat qa = SlipAnalysis({Make(r)}, WithA(kTruth.a, 0.2e-3)).repeats[0];
  const double rel = std::hypot(qa.torque_slip.sd / qa.torque_slip.value, 0.2e-3 / kTruth.a);
  EXPECT_NEAR(qa.mu.sd / qa.mu.value, rel, 1e-3 * rel);
  const auto& b = qa.budget;
  EXPECT_NEAR(b.torque + b.torque_offset + b.plateau_correction + b.P + b.a, 1, 1e-12);
  EXPECT_EQ(b.dominant, "a");
  EXPECT_NEAR(b.a, std::pow(0.2e-3 / kTruth.a / rel, 2), 1e-3);
}

// Protects: a negative twist is mirrored, a negative (compression-sign) force is used as |P| and
// said so; mu is unchanged.
TEST(Slip, NegativeTwistAndCompressionSignForce) {
  Ramp r;
  r.sign = -1, r.P_sign = -1, r.offset = -3e-4;
  const SlipResult s = SlipAnalysis({Make(r)}, WithA());
  ASSERT_EQ(s.status, "ok");
  const SlipRepeat& q = s.repeats[0];
  EXPECT_EQ(q.sign, -1);
  EXPECT_NEAR(q.P.value, kP, 0.005 * kP);
  EXPECT_NEAR(q.mu.value, kTruth.mu, 0.01 * kTruth.mu);
  EXPECT_NEAR(q.torque_offset.value, r.offset, 4 * q.torque_offset.sd);
  bool said = false;
  for (const auto& w : q.warnings) said |= w.find("negative (compression-sign") != std::string::npos;
  EXPECT_TRUE(said);
}

// Protects: the offset from the unloaded end (the normal force back to zero) when the test
// starts moving at once.
TEST(Slip, OffsetFromTheUnloadedEnd) {
  Ramp r;
  r.rest = 0, r.offset = 4e-4;
  TorsionTest t = Make(r);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> z(0.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    t.time_s.push_back(t.time_s.back() + 0.01);
    t.beta_rad.push_back(t.beta_rad.back());
    t.omega_rad_s.push_back(0);
    t.torque_Nm.push_back(r.offset + r.sigma * z(rng));
    t.P_N.push_back(0.01 * z(rng));
  }
  const SlipRepeat q = SlipAnalysis({t}, WithA()).repeats[0];
  EXPECT_EQ(q.torque_offset_source, "unloaded_end");
  EXPECT_EQ(q.torque_offset_points, 20u);
  EXPECT_NEAR(q.mu.value, kTruth.mu, 0.01 * kTruth.mu);
}

// Protects: --window overrides the search; fewer than 5 points is an InputError naming it; a
// window on the rise is no_full_slip.
TEST(Slip, GivenWindow) {
  const TorsionTest t = Make(Ramp{});
  SlipOptions o = WithA();
  o.window_lo = 0.1, o.window_hi = 0.25;
  const SlipRepeat q = SlipAnalysis({t}, o).repeats[0];
  EXPECT_EQ(q.status, "ok");
  EXPECT_FALSE(q.window->automatic);
  EXPECT_GE(q.window->start_rad, 0.1);
  EXPECT_LE(q.window->end_rad, 0.25);
  EXPECT_NEAR(q.mu.value, kTruth.mu, 0.01 * kTruth.mu);
  o.window_lo = 0.1, o.window_hi = 0.1004;
  try {
    SlipAnalysis({t}, o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--window 0.1:0.1004"), std::string::npos) << e.what();
  }
  o.window_lo = 0.005, o.window_hi = 0.02;
  EXPECT_EQ(SlipAnalysis({t}, o).status, "no_full_slip");
}

// Protects: the plateau correction M_slip = mean(M_i)/mean(f(x_i)/f(inf)) (slip.h, THE WINDOW).
// A window given over 0.5 .. 0.85 twist scales of a noise-free exact ramp, where the torque is
// still rising through its last ~1 % (yet full slip by the slope test): the raw window mean is
// ~0.08 % low, the corrected plateau gives M and mu to 1e-4. Without the correction (or with f
// taken at the wrong x) this fails by several times the tolerance: the correction itself is
// checked to exceed 5e-4.
TEST(Slip, PlateauCorrectionOnTheApproach) {
  Ramp r;
  r.sigma = 1e-7 * kPlateau, r.P_sd = 0;  // (nearly) noise-free: the window's statistics stay defined
  r.n = 2000, r.beta_max = 0.3;
  SlipOptions o = WithA();
  o.torque_offset = 0.0;
  o.window_lo = 0.5 * kTwistScale, o.window_hi = 0.85 * kTwistScale;
  const SlipResult s = SlipAnalysis({Make(r)}, o);
  ASSERT_EQ(s.status, "ok") << (s.warnings.empty() ? "" : s.warnings[0]);
  const SlipRepeat& q = s.repeats[0];
  ASSERT_TRUE(q.window.has_value());
  EXPECT_GT(q.window->correction, 5e-4) << "the window must start where the correction matters";
  EXPECT_NEAR(q.torque_slip.value, kPlateau, 1e-4 * kPlateau);
  EXPECT_NEAR(q.mu.value, kTruth.mu, 1e-4 * kTruth.mu);
  EXPECT_TRUE(Covers(q.mu, kTruth.mu));
}

// Protects: the Hertz P exponent. With a from Hertz, a = (3 P R_rel/(4 E*))^(1/3) (Johnson 1985,
// Contact Mechanics, Eq. 4.22), mu = 16 M/(3 pi P a) ~ M P^(-4/3): the same torque record read
// with P twice as large gives mu smaller by 2^(4/3) exactly, and a larger by 2^(1/3) (a wrong
// exponent in the contact radius, e.g. P^(1/2), fails both).
TEST(Slip, HertzContactRadiusScalesAsPToTheOneThird) {
  const double R = 0.035, Estar = 3 * kP * (R / 2) / (4 * std::pow(kTruth.a, 3));
  Ramp r;
  r.P_sd = 0;
  const TorsionTest t1 = Make(r);
  TorsionTest t2 = t1;
  for (double& P : t2.P_N) P *= 2;
  SlipOptions o;
  o.hertz = SlipHertz{R, Estar, false, 0, 0};
  o.P_from_option = true;
  const SlipRepeat q1 = SlipAnalysis({t1}, o).repeats[0], q2 = SlipAnalysis({t2}, o).repeats[0];
  ASSERT_EQ(q1.status, "ok");
  ASSERT_EQ(q2.status, "ok");
  EXPECT_NEAR(q1.a.value, kTruth.a, 1e-12 * kTruth.a);
  EXPECT_NEAR(q2.a.value / q1.a.value, std::cbrt(2.0), 1e-13);
  EXPECT_NEAR(q1.mu.value / q2.mu.value, std::pow(2.0, 4.0 / 3.0), 1e-12);
}

// Protects: P's weight in mu's uncertainty under Hertz. First-order propagation (GUM) of
// mu ~ M P^(-4/3): u(mu)/mu = sqrt((u(M)/M)^2 + (4/3 u(P)/P)^2) with a's own parts zero (no R_sd,
// Estar_sd). A noisy normal force (10 % per point) makes P's share dominate, so a weight of 1
// instead of 4/3 (mu ~ M/P, the --a case) changes u(mu) by a quarter and fails.
TEST(Slip, HertzPropagatesPWithFourThirds) {
  const double R = 0.035, Estar = 3 * kP * (R / 2) / (4 * std::pow(kTruth.a, 3));
  Ramp r;
  r.P_sd = 0.1 * kP;
  SlipOptions o;
  o.hertz = SlipHertz{R, Estar, false, 0, 0};
  o.torque_offset = 0.0;
  const SlipRepeat q = SlipAnalysis({Make(r)}, o).repeats[0];
  ASSERT_EQ(q.status, "ok");
  const double uM = q.torque_slip.sd / q.torque_slip.value, uP = q.P.sd / q.P.value;
  ASSERT_GT(uP, 0);
  EXPECT_NEAR(q.mu.sd / q.mu.value, std::hypot(uM, 4.0 / 3.0 * uP), 1e-9 * uP);
  EXPECT_GT(q.budget.P, 0.9);
  EXPECT_EQ(q.budget.dominant, "P");
  EXPECT_NEAR(q.mu.value, kTruth.mu, 0.01 * kTruth.mu);
}

// Protects: repeats give one mu each and their mean with the t interval over repeats
// (mean -/+ t_{k-1} sd/sqrt(k)), like the seed's 0.27 +- 0.08.
TEST(Slip, RepeatsGiveMeanWithInterval) {
  std::vector<TorsionTest> tests;
  for (const double mu : {0.25, 0.27, 0.29}) {
    Ramp r;
    r.p.mu = mu, r.sigma = 0, r.P_sd = 0, r.omega = 1e-9;
    tests.push_back(Make(r));
  }
  const SlipResult s = SlipAnalysis(tests, WithA());
  ASSERT_EQ(s.status, "ok");
  ASSERT_EQ(s.repeats.size(), 3u);
  ASSERT_TRUE(s.mean.has_value());
  EXPECT_NEAR(s.mean->mu.value, 0.27, 1e-7);
  EXPECT_NEAR(s.mean->sd, 0.02, 1e-7);
  const double half = fit::StudentTQuantile(0.975, 2) * s.mean->sd / std::sqrt(3.0);
  EXPECT_NEAR(s.mean->mu.hi - s.mean->mu.value, half, 1e-12);
  EXPECT_NEAR(s.mean->mu.value - s.mean->mu.lo, half, 1e-12);
  EXPECT_EQ(s.mean->n, 3u);
}

// Protects: bad input is an error naming the test: no torque, no normal force.
TEST(Slip, BadInput) {
  TorsionTest t = Make(Ramp{});
  TorsionTest no_torque = t;
  no_torque.torque_Nm.clear();
  EXPECT_THROW(SlipAnalysis({no_torque}, WithA()), InputError);
  TorsionTest no_P = t;
  no_P.P_N.clear();
  try {
    SlipAnalysis({no_P}, WithA());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--P"), std::string::npos);
  }
  EXPECT_THROW(SlipAnalysis({t}, SlipOptions{}), UsageError);  // no a
}

}  // namespace
}  // namespace twistfit::analysis
