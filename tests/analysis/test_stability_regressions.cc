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
    EXPECT_FALSE(v.ok_but_wrong(false)) << what << ": " << v.Describe();
    EXPECT_FALSE(v.silent_wrong(false)) << what << ": " << v.Describe();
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

}  // namespace
}  // namespace twistfit::testing
