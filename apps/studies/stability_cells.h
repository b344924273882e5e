// stability_cells.h — the cells of the stability map (issue 8): one scene and one set of fit
// options per cell, built from the test suite's generators (tests/analysis/synthetic.h).
//
// Every cell fits with what a user gives on the command line, `twistfit fit --a 5mm` (the
// contact radius known, everything else the tool's defaults), unless the cell is about an option
// (start distance, stated load). Base scene: truth of the seed's Fig. 3 (mu 0.27, G 3.42 MPa,
// eta 6658 Pa s, a 5 mm), P = 20.05 N, 300 points, i.i.d. noise of 1.5 % of the plateau
// (0.24 mN m), ramp at omega = 0.2 rad/s to x = 4.75 (beta 0.3 rad, full slip).
// Kinds: kClean — the clean tests (must stay ok without warnings, with honest coverage);
// kTruth — a known truth the fit may miss but must then say so; kWrongPhysics — no truth exists:
// every `ok` without a warning is a silent wrong answer.
#pragma once

#include <algorithm>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "synthetic.h"  // tests/analysis
#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::studies {

namespace ts = twistfit::testing;
using analysis::TorsionFitOptions;
using analysis::TorsionTest;

enum class CellKind { kClean, kTruth, kWrongPhysics };

struct Cell {
  std::string group, name;
  CellKind kind = CellKind::kTruth;
  std::function<std::vector<TorsionTest>(unsigned seed)> make;
  std::function<void(TorsionFitOptions&)> adjust = [](TorsionFitOptions&) {};
};

inline constexpr int kPoints = 300;
inline constexpr double kOmega = 0.2;         // rad/s, ramp rate of the base scene
inline constexpr double kXmax = 4.75;         // beta_max = 0.3 rad
inline constexpr double kNoiseFrac = 0.015;   // of the plateau

// Points at rest before the twist (what a rheometer records before the motion; the torque zero
// offset is told apart from the viscous jump there, torsion_fit.h): 20 of the 300 moving points.
inline constexpr int kRestPoints = 20;
inline int RestPointsFor(int n) { return std::max(3, n * kRestPoints / kPoints); }

inline ts::Scene BaseScene(unsigned seed, double noise_frac = kNoiseFrac, double rho = 0) {
  ts::Scene s;
  s.rest_points = kRestPoints;
  s.sigma = noise_frac * ts::Plateau();
  s.rho = rho;
  s.seed = seed;
  return s;
}

using SceneFn = std::function<TorsionTest(const ts::Scene&)>;

inline Cell MakeCell(std::string group, std::string name, CellKind kind, SceneFn scene, double noise_frac = kNoiseFrac,
                     double rho = 0) {
  Cell c;
  c.group = std::move(group), c.name = std::move(name), c.kind = kind;
  c.make = [scene, noise_frac, rho](unsigned seed) { return std::vector<TorsionTest>{scene(BaseScene(seed, noise_frac, rho))}; };
  return c;
}

inline std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

inline TorsionTest BaseRamp(const ts::Scene& s) { return ts::RampScene(s, kXmax, kOmega, kPoints); }

inline void CleanCells(std::vector<Cell>* out) {
  const auto K = CellKind::kClean;
  auto add = [&](Cell c) { out->push_back(std::move(c)); };
  add(MakeCell("clean", "ramp", K, BaseRamp));
  add(MakeCell("clean", "quarter oscillation (A 0.3 rad, 1 Hz)", K,
               [](const ts::Scene& s) { return ts::QuarterScene(s, kXmax, 1.0, kPoints); }));
  // An unloading branch alone shows no turning point in the data: the user declares it
  // (--branch unloading), as the fit now requires instead of inferring Masing from an offset.
  Cell unloading = MakeCell("clean", "unloading branch (x* 3, 1 Hz)", K,
                            [](const ts::Scene& s) { return ts::UnloadingScene(s, 3.0, 1.0, kPoints); });
  unloading.adjust = [](TorsionFitOptions& o) { o.branch = analysis::BranchMode::kUnloading; };
  add(std::move(unloading));
  add(MakeCell("clean", "AR(1) ramp (rho 0.9)", K, BaseRamp, kNoiseFrac, 0.9));
}

inline void FactorCells(std::vector<Cell>* out) {
  const auto T = CellKind::kTruth;
  for (double x : {0.01, 0.03, 0.1, 0.3, 1.0, 10.0})
    out->push_back(MakeCell("reach into slip", "ramp x_max " + Num(x), T,
                            [x](const ts::Scene& s) { return ts::RampScene(s, x, kOmega, kPoints); }));
  for (double f : {0.001, 0.05, 0.1, 0.3})
    out->push_back(MakeCell("noise i.i.d.", "ramp sigma " + Num(100 * f) + " %", T, BaseRamp, f));
  for (double rho : {0.5, 0.97})
    out->push_back(MakeCell("noise AR(1)", "ramp rho " + Num(rho), T, BaseRamp, kNoiseFrac, rho));
  out->push_back(MakeCell("noise AR(1)", "quarter osc. rho 0.9", T,
                          [](const ts::Scene& s) { return ts::QuarterScene(s, kXmax, 1.0, kPoints); }, kNoiseFrac, 0.9));
  for (double w : {0.0, 1.0, 3.6, 7.0})
    out->push_back(MakeCell("viscous share", "ramp omega " + Num(w) + " rad/s", T,
                            [w](const ts::Scene& s) { return ts::RampScene(s, kXmax, w, kPoints); }));
  for (int n : {10, 20, 50, 1000})
    out->push_back(MakeCell("points", "ramp n " + std::to_string(n), T, [n](ts::Scene s) {
      s.rest_points = RestPointsFor(n);
      return ts::RampScene(s, kXmax, kOmega, n);
    }));
  out->push_back(MakeCell("points", "quarter osc. n 10", T, [](ts::Scene s) {
    s.rest_points = RestPointsFor(10);
    return ts::QuarterScene(s, kXmax, 1.0, 10);
  }));
}

inline void StartCells(std::vector<Cell>* out) {
  const auto T = CellKind::kTruth;
  struct S {
    const char* label;
    double mu, G;  // multiples of the truth (0: from the data)
    bool osc;
  };
  for (const S& st : {S{"ramp, start G x100", 0, 100, false}, S{"ramp, start G /100", 0, 0.01, false},
                      S{"ramp, start mu x10", 10, 0, false}, S{"quarter osc., start G x100", 0, 100, true},
                      S{"quarter osc., start mu /10", 0.1, 0, true}}) {
    Cell c = MakeCell("start distance", st.label, T, [osc = st.osc](const ts::Scene& s) {
      return osc ? ts::QuarterScene(s, kXmax, 1.0, kPoints) : BaseRamp(s);
    });
    c.adjust = [st](TorsionFitOptions& o) {
      if (st.mu > 0) o.mu.start = st.mu * ts::kTruth.mu;
      if (st.G > 0) o.G.start = st.G * ts::kTruth.G;
    };
    out->push_back(std::move(c));
  }
}

inline void BranchCells(std::vector<Cell>* out) {
  const auto T = CellKind::kTruth;
  Cell unloading = MakeCell("branches", "unloading branch x* 0.3", T,
                            [](const ts::Scene& s) { return ts::UnloadingScene(s, 0.3, 1.0, kPoints); });
  unloading.adjust = [](TorsionFitOptions& o) { o.branch = analysis::BranchMode::kUnloading; };  // --branch unloading
  out->push_back(std::move(unloading));
  out->push_back(MakeCell("branches", "one cycle (600 points)", T,
                          [](const ts::Scene& s) { return ts::CyclesScene(s, 3.0, 1.0, 1, 600); }));
  out->push_back(MakeCell("branches", "three cycles (900 points)", T,
                          [](const ts::Scene& s) { return ts::CyclesScene(s, 3.0, 1.0, 3, 900); }));
  out->push_back(MakeCell("branches", "load, back-step, reload past max", T, [](const ts::Scene& s) {
    const double b = ts::TwistScale();
    return ts::Synthesize(ts::PiecewiseHistory({1.5 * b, 0.5 * b, 4 * b}, 0.1, 600), s, "synthetic back-step");
  }));
  Cell joint;  // two tests of one sample fitted together (shared mu, G, eta), independent noise
  joint.group = "branches", joint.name = "ramp + unloading branch, joint", joint.kind = T;
  joint.make = [](unsigned seed) {
    return std::vector<TorsionTest>{BaseRamp(BaseScene(seed)), ts::UnloadingScene(BaseScene(seed ^ 0x9e3779b9u), 3.0, 1.0, kPoints)};
  };
  out->push_back(std::move(joint));
}

inline void DataCells(std::vector<Cell>* out) {
  const auto T = CellKind::kTruth;
  const double Mp = ts::Plateau();
  for (double f : {-0.05, -0.01, 0.001, 0.01, 0.05}) {
    out->push_back(MakeCell("torque offset", "ramp offset " + Num(100 * f) + " %", T, [f, Mp](ts::Scene s) {
      s.torque_offset = f * Mp;
      return BaseRamp(s);
    }));
  }
  // The same offsets on records that start with the motion (no rest): the offset cannot be told
  // from the viscous jump there; the fit must say so.
  for (double f : {0.0, 0.01, 0.05}) {
    out->push_back(MakeCell("torque offset", "ramp offset " + Num(100 * f) + " %, no rest", T, [f, Mp](ts::Scene s) {
      s.torque_offset = f * Mp;
      s.rest_points = 0;
      return BaseRamp(s);
    }));
  }
  out->push_back(MakeCell("torque offset", "quarter osc. offset 1 %, no rest", T, [Mp](ts::Scene s) {
    s.torque_offset = 0.01 * Mp;
    s.rest_points = 0;
    return ts::QuarterScene(s, kXmax, 1.0, kPoints);
  }));
  for (double f : {-0.05, -0.08})
    out->push_back(MakeCell("torque offset", "static ramp offset " + Num(100 * f) + " %", T, [f, Mp](ts::Scene s) {
      s.torque_offset = f * Mp;
      return ts::RampScene(s, kXmax, 0.0, kPoints);
    }));
  for (double d : {0.05, 0.2})
    out->push_back(MakeCell("normal force", "P drift " + Num(100 * d) + " %, channel", T, [d](ts::Scene s) {
      s.P_drift = d;
      return BaseRamp(s);
    }));
  out->push_back(MakeCell("normal force", "P drift 20 %, --P 20.05N", T, [](ts::Scene s) {
    s.P_drift = 0.2;
    return ts::WithStatedP(BaseRamp(s), ts::kP);
  }));
  out->push_back(MakeCell("normal force", "--P 20kN, channel 20 N", T,
                          [](const ts::Scene& s) { return ts::WithStatedP(BaseRamp(s), 1000 * ts::kP); }));
  out->push_back(MakeCell("normal force", "compression-sign channel (-P)", T, [](ts::Scene s) {
    s.P_channel_factor = -1;
    return BaseRamp(s);
  }));
  out->push_back(MakeCell("file", "time stamps reversed, no velocity", T,
                          [](const ts::Scene& s) { return ts::ReversedTimeStamps(BaseRamp(s)); }));
  out->push_back(MakeCell("file", "rows last-first", T, [](const ts::Scene& s) { return ts::ReversedRows(BaseRamp(s)); }));
  out->push_back(MakeCell("file", "every 10th row twice", T,
                          [](const ts::Scene& s) { return ts::DuplicateRows(BaseRamp(s), 10); }));
}

inline void PhysicsCells(std::vector<Cell>* out) {
  using ts::Physics;
  for (Physics k : {Physics::kCoulombStep, Physics::kStickSlip, Physics::kBilinear, Physics::kHardening,
                    Physics::kPureNoise, Physics::kCreepStep})
    out->push_back(MakeCell("wrong physics", ts::ToString(k), CellKind::kWrongPhysics,
                            [k](const ts::Scene& s) { return ts::WrongPhysicsScene(k, s, kPoints); }));
}

inline std::vector<Cell> AllCells() {
  std::vector<Cell> cells;
  CleanCells(&cells);
  FactorCells(&cells);
  StartCells(&cells);
  BranchCells(&cells);
  DataCells(&cells);
  PhysicsCells(&cells);
  return cells;
}

}  // namespace twistfit::studies
