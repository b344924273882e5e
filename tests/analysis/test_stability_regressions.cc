// Regression tests of the stability map (issue 8, data/figures/stability_map.md): every failure the
// map found, pinned to the seeds that showed it (Scene::seed values from the map's --detail
// listing; tests/analysis/synthetic.h rebuilds the data from them). Each fit is the CLI's
// `twistfit fit --a 5mm` with the defaults. The contract of issue 8, judged by fit_verdict.h:
//   - never "ok but wrong": status ok with an interval of mu, G or eta that misses the truth by
//     more than two half-widths (a warning does not make a wrong answer right);
//   - never silently incomplete: status ok, no warning, and under 80 % of the points used;
//   - wrong physics (no truth exists) never comes back ok.
// A fit may answer with another status, or warn, or be right: all three satisfy the contract.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fit_verdict.h"
#include "synthetic.h"
#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::testing {
namespace {

using analysis::TorsionFitOptions;
using analysis::TorsionFitResult;
using analysis::TorsionTest;

Scene Base(unsigned seed, double noise_frac = 0.015) {
  Scene s;
  s.sigma = noise_frac * Plateau();
  s.seed = seed;
  return s;
}
TorsionTest BaseRamp(const Scene& s) { return RampScene(s, 4.75, 0.2, 300); }  // 0.2 rad/s to 0.3 rad

TorsionFitOptions CliDefaults() {
  TorsionFitOptions o;
  o.a.fixed = kTruth.a;  // --a 5mm
  return o;
}

// Fits and checks the contract; returns the result for case-specific checks.
TorsionFitResult ExpectHonest(const TorsionTest& t, const std::string& what, bool wrong_physics = false,
                              const TorsionFitOptions& o = CliDefaults()) {
  const TorsionFitResult r = FitTorsion({t}, o);
  const Verdict v = Judge(r, {t}, kTruth);
  if (wrong_physics) {
    EXPECT_NE(r.status, "ok") << what << ": wrong physics came back ok: " << v.Describe();
  } else {
    EXPECT_FALSE(v.ok_but_wrong(false) || v.silent_wrong(false)) << what << ": " << v.Describe();
  }
  return r;
}

// What works today and must keep working: the clean tests stay ok without warnings and right
// (seeds 1-5 of each), a P drift of 20 % read from the channel point by point is fitted right,
// and a start 100x off on a ramp finds the truth.
TEST(StabilityRegression, CleanTestsStayQuietlyOkAndRight) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Scene ar = Base(seed);
    ar.rho = 0.9;
    const TorsionTest tests[4] = {BaseRamp(Base(seed)), QuarterScene(Base(seed), 4.75, 1.0, 300),
                                  UnloadingScene(Base(seed), 3.0, 1.0, 300), BaseRamp(ar)};
    for (const auto& t : tests) {
      const auto r = ExpectHonest(t, t.source + " seed " + std::to_string(seed));
      EXPECT_EQ(r.status, "ok") << t.source << " seed " << seed;
      EXPECT_TRUE(r.warnings.empty()) << t.source << " seed " << seed << ": " << r.warnings.front();
    }
  }
}

TEST(StabilityRegression, DriftingChannelAndDistantStartOnARamp) {
  Scene s = Base(3);
  s.P_drift = 0.2;
  ExpectHonest(BaseRamp(s), "P drift 20 %, channel");
  TorsionFitOptions o = CliDefaults();
  o.G.start = 100 * kTruth.G;
  const auto r = ExpectHonest(BaseRamp(Base(4)), "ramp --start G x100", false, o);
  EXPECT_EQ(r.status, "ok");
}

// §2 (fixed by 3bc5525, at_bound / poor_fit): --start G 100x the truth on a quarter oscillation
// stayed far from it (G 2.5x, ok).
TEST(StabilityRegression, DistantStartOnAnOscillationIsNotOk) {
  TorsionFitOptions o = CliDefaults();
  o.G.start = 100 * kTruth.G;
  for (unsigned seed : {1973892692u, 2162109360u, 4010518303u})
    ExpectHonest(QuarterScene(Base(seed), 4.75, 1.0, 300), "quarter osc. --start G x100 seed " + std::to_string(seed), false, o);
}

// §4 (lack of fit, fixed in 3bc5525): wrong physics came back ok with no lack-of-fit check.
TEST(StabilityRegression, WrongPhysicsIsNotOk) {
  struct C {
    Physics kind;
    unsigned seed;
  };
  for (const C& c : {C{Physics::kStickSlip, 776512026u}, C{Physics::kBilinear, 2579290093u},
                     C{Physics::kHardening, 736729895u}, C{Physics::kPureNoise, 610072526u},
                     C{Physics::kCreepStep, 1530147424u}})
    ExpectHonest(WrongPhysicsScene(c.kind, Base(c.seed), 300), std::string(ToString(c.kind)) + " seed " + std::to_string(c.seed), true);
}

// §4/§7 (fixed in 3bc5525: lack of fit, at_bound): a P channel drifting 20 % under a stated --P
// (mu 11 % high, ok), a --P 1000x the channel (mu at its bound, ok), rows written last first
// (mu at its bound, ok).
TEST(StabilityRegression, LoadAndRowOrderContradictionsAreNotOk) {
  for (unsigned seed : {3913604296u, 210138195u, 969653082u}) {
    Scene s = Base(seed);
    s.P_drift = 0.2;
    ExpectHonest(WithStatedP(BaseRamp(s), kP), "P drift 20 % with --P seed " + std::to_string(seed));
  }
  ExpectHonest(WithStatedP(BaseRamp(Base(7)), 1000 * kP), "--P 20kN on a 20 N channel");
  ExpectHonest(ReversedRows(BaseRamp(Base(11))), "rows last-first");
}


}  // namespace
}  // namespace twistfit::testing
