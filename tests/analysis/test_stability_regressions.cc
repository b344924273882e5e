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

#include <cmath>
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
// A record as a rheometer writes it: 20 points at rest before the twist starts (the map's base
// scene, apps/studies/stability_cells.h). Only there is the torque zero offset told apart from the
// viscous jump; a record that starts with the motion gets the warning that it is not.
Scene Rest(Scene s, int points = 20) {
  s.rest_points = points;
  return s;
}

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

// A warning that names the cause (not any warning: the offset's own warning on a record without
// rest must not stand in for another check).
bool Says(const TorsionFitResult& r, const std::string& needle) {
  for (const auto& w : r.warnings)
    if (w.find(needle) != std::string::npos) return true;
  return false;
}

// What works today and must keep working: the clean tests (recorded with their rest before the
// twist; the unloading branch starts at its turning point) stay ok without warnings and right
// (seeds 1-5 of each), a P drift of 20 % read from the channel point by point is fitted right,
// and a start 100x off on a ramp finds the truth.
TEST(StabilityRegression, CleanTestsStayQuietlyOkAndRight) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Scene ar = Rest(Base(seed));
    ar.rho = 0.9;
    const TorsionTest tests[4] = {BaseRamp(Rest(Base(seed))), QuarterScene(Rest(Base(seed)), 4.75, 1.0, 300),
                                  UnloadingScene(Base(seed), 3.0, 1.0, 300), BaseRamp(ar)};
    for (const auto& t : tests) {
      // A record that starts at a turning point is said so (--branch unloading): Masing is
      // never inferred from the data's first torque (issue 8 §1).
      TorsionFitOptions o = CliDefaults();
      if (&t == &tests[2]) o.branch = analysis::BranchMode::kUnloading;
      const auto r = ExpectHonest(t, t.source + " seed " + std::to_string(seed), false, o);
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

// §1: a loading ramp whose first torque is off zero (a zero offset of -5 % of the plateau on a
// static ramp) was read as a Masing branch with mu halved. Masing applies only at a turning
// point of the data, never from an offset.
TEST(StabilityRegression, OffsetNeverMakesAMasingBranch) {
  for (unsigned seed : {297417508u, 391525842u, 1151040729u}) {
    Scene s = Base(seed);
    s.torque_offset = -0.05 * Plateau();
    const auto r = ExpectHonest(RampScene(s, 4.75, 0.0, 300), "static ramp offset -5 % seed " + std::to_string(seed));
    ASSERT_EQ(r.branches.size(), 1u);
    EXPECT_EQ(r.branches[0].kind, "virgin") << seed;
  }
}

// §1: with noise of 10 % of the plateau the first torque is off zero by chance: Masing, mu halved.
TEST(StabilityRegression, NoiseNeverMakesAMasingBranch) {
  for (unsigned seed : {3984414595u, 1181625882u, 2700655656u}) {
    const auto r = ExpectHonest(BaseRamp(Base(seed, 0.10)), "ramp sigma 10 % seed " + std::to_string(seed));
    ASSERT_EQ(r.branches.size(), 1u);
    EXPECT_EQ(r.branches[0].kind, "virgin") << seed;
  }
}

// §2: a viscous jump about the plateau (omega 3.6 rad/s) sent the single start into a local
// minimum (G 32x low, tight intervals, no warning).
TEST(StabilityRegression, ViscousJumpLocalMinimumIsNotOk) {
  for (unsigned seed : {1565057065u, 2371626119u, 1302935039u})
    ExpectHonest(RampScene(Base(seed), 4.75, 3.6, 300), "ramp omega 3.6 seed " + std::to_string(seed));
}

// §3: a torque zero offset of 1-5 % of the plateau went straight into mu (coverage of mu 0 %).
// Recorded with its rest before the twist (the map's scene), the offset is fitted as
// `torque_offset` with an interval that holds the truth, and mu is right. A record that starts
// with the motion cannot tell the offset from the viscous jump (torsion_fit.h): there the fit
// must say that the offset goes into mu. (Changed from t8map's version, which used records
// without rest only: those cannot be told from a clean record, see the report of t8.)
TEST(StabilityRegression, TorqueOffsetDoesNotGoIntoMu) {
  struct C {
    double frac;
    unsigned seed;
  };
  for (const C& c : {C{-0.05, 4246530226u}, C{-0.01, 406460989u}, C{0.01, 2830526925u}, C{0.01, 2427242398u},
                     C{0.05, 1906978067u}}) {
    const std::string what = "ramp offset " + std::to_string(100 * c.frac) + " % seed " + std::to_string(c.seed);
    Scene s = Rest(Base(c.seed));
    s.torque_offset = c.frac * Plateau();
    const auto r = ExpectHonest(BaseRamp(s), what + ", with rest");
    const fit::ParameterResult* off = nullptr;
    for (const auto& p : r.core.parameters)
      if (p.name == "torque_offset") off = &p;
    ASSERT_NE(off, nullptr) << what << ": no torque_offset parameter";
    ASSERT_TRUE(off->ci.has_value()) << what;
    const double w = off->ci->upper - off->ci->lower;
    EXPECT_TRUE(s.torque_offset >= off->ci->lower - w && s.torque_offset <= off->ci->upper + w)
        << what << ": offset " << off->value << " [" << off->ci->lower << ", " << off->ci->upper << "], truth " << s.torque_offset;
    Scene bare = Base(c.seed);  // no rest: said
    bare.torque_offset = s.torque_offset;
    const auto q = FitTorsion({BaseRamp(bare)}, CliDefaults());
    bool said = false;
    for (const auto& m : q.warnings) said |= m.find("torque zero offset not determined") != std::string::npos;
    EXPECT_TRUE(said || q.status != "ok") << what << ", no rest: nothing said about the offset";
  }
}

// §6: on an unloading branch `auto` dropped eta and G absorbed the viscous term (6 of 500 clean
// fits; 10 of 60 at x* 0.3).
TEST(StabilityRegression, DroppedEtaDoesNotBiasG) {
  for (unsigned seed : {949557703u, 2105708902u, 459071388u})
    ExpectHonest(UnloadingScene(Base(seed), 3.0, 1.0, 300), "unloading x* 3 seed " + std::to_string(seed));
  for (unsigned seed : {1409126895u, 1812411422u, 4232118584u})
    ExpectHonest(UnloadingScene(Base(seed), 0.3, 1.0, 300), "unloading x* 0.3 seed " + std::to_string(seed));
}

// §7: cycles were fitted on their first monotone run only (8-25 % of the points, no warning).
TEST(StabilityRegression, CyclesUseTheirPointsOrSaySo) {
  const double b = TwistScale();
  ExpectHonest(CyclesScene(Base(1619028683u), 3.0, 1.0, 1, 600), "one cycle");
  ExpectHonest(CyclesScene(Base(2271195857u), 3.0, 1.0, 3, 900), "three cycles");
  ExpectHonest(Synthesize(PiecewiseHistory({1.5 * b, 0.5 * b, 4 * b}, 0.1, 600), Base(3545977278u)), "back-step");
}

// §7: a compression-sign normal-force channel gave a negative torque_max with a reversed
// interval [0, -0.016]. Use |P| and say so; never a reversed interval.
TEST(StabilityRegression, CompressionSignChannelIsFlagged) {
  Scene s = Base(740066428u);
  s.P_channel_factor = -1;
  const auto r = ExpectHonest(BaseRamp(s), "compression-sign channel");
  ASSERT_TRUE(r.torque_max.ci.has_value());
  EXPECT_GT(r.torque_max.value, 0);
  EXPECT_LE(r.torque_max.ci->lower, r.torque_max.ci->upper);
  EXPECT_TRUE(Says(r, "compression-sign")) << "a negative normal force: nothing said";
}

// §7: time stamps reversed with no velocity column (omega derived with the wrong sign): G +6 %,
// coverage 0 %, nothing said.
TEST(StabilityRegression, ReversedTimeStampsAreFlagged) {
  for (unsigned seed : {1393451660u, 3624942154u, 3362820128u}) {
    const auto r = ExpectHonest(ReversedTimeStamps(BaseRamp(Base(seed))), "reversed time stamps seed " + std::to_string(seed));
    EXPECT_TRUE(r.status != "ok" || Says(r, "time stamps decrease")) << "reversed time stamps: nothing said, seed " << seed;
  }
}

// §7: duplicate rows (every 10th written twice): harmless numerically, but nothing said; and
// (fourth session of 16 December) said dropped but fitted all the same (checks.cc, Permute).
TEST(StabilityRegression, DuplicateRowsAreFlagged) {
  const auto base = BaseRamp(Base(12));
  const auto d = ExpectHonest(DuplicateRows(base, 10), "duplicate rows");
  EXPECT_TRUE(Says(d, "duplicate rows")) << "duplicate rows: nothing said";
  // The count said is the rows written twice (rows 0, 10, 20, ...), and what is fitted is the
  // record without them: the same parameters, bit for bit, as the fit of the same five channels
  // (those DuplicateRows copies) written once.
  const std::size_t twice = (base.beta_rad.size() + 9) / 10;
  EXPECT_TRUE(Says(d, ": " + std::to_string(twice) + " duplicate rows (")) << twice << " duplicates expected";
  TorsionTest once;
  once.source = base.source;
  once.time_s = base.time_s, once.beta_rad = base.beta_rad, once.torque_Nm = base.torque_Nm;
  once.omega_rad_s = base.omega_rad_s, once.P_N = base.P_N;
  const auto o = FitTorsion({once}, CliDefaults());
  ASSERT_EQ(d.core.parameters.size(), o.core.parameters.size());
  for (std::size_t j = 0; j < o.core.parameters.size(); ++j)
    EXPECT_EQ(d.core.parameters[j].value, o.core.parameters[j].value) << o.core.parameters[j].name;
}

// §5: data that barely leave stick (x_max 0.01): mu 5x low with a tight interval and nothing said.
// Protects the warning that mu is extrapolated from the stick region (torsion_fit.cc,
// kSlipReachedX); the status is not yet changed (see the README's failure-mode table).
TEST(StabilityRegression, NearStickSaysMuIsExtrapolated) {
  for (unsigned seed : {3052027769u, 3455312296u, 511361082u}) {
    const auto r = FitTorsion({RampScene(Rest(Base(seed)), 0.01, 0.2, 300)}, CliDefaults());
    EXPECT_TRUE(r.status != "ok" || Says(r, "extrapolated from the curvature of the stick region")) << "seed " << seed;
  }
  const auto full = FitTorsion({BaseRamp(Rest(Base(1)))}, CliDefaults());  // full slip: not said
  EXPECT_FALSE(Says(full, "extrapolated")) << full.warnings.size();
}

// §5: few points far from linearity (a quarter oscillation of 10 points): the Wald check
// (torsion_intervals.h) switches to profile intervals, and the result says so; a clean ramp of
// 300 points keeps Wald.
TEST(StabilityRegression, FarFromLinearityUsesProfileIntervals) {
  int profile = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    Scene s = Rest(Base(seed), 3);
    const auto r = FitTorsion({QuarterScene(s, 4.75, 1.0, 10)}, CliDefaults());
    if (r.interval_method == "profile") {
      ++profile;
      EXPECT_TRUE(r.wald_check.off()) << seed;
      // Each parameter's ci_method says what it got (a profile that fails keeps Wald, warned).
      int profiled = 0;
      for (const auto& p : r.core.parameters) profiled += p.ci_method == fit::IntervalKind::kProfile;
      EXPECT_GT(profiled, 0) << seed;
    }
  }
  EXPECT_GT(profile, 0) << "no 10-point quarter oscillation was found far from linearity";
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto r = FitTorsion({BaseRamp(Rest(Base(seed)))}, CliDefaults());
    EXPECT_EQ(r.interval_method, "wald") << seed << ": min rise " << r.wald_check.min_rise;
    EXPECT_TRUE(r.wald_check.ran) << seed;
  }
}

}  // namespace
}  // namespace twistfit::testing

namespace twistfit::testing {
namespace {

// §4: a Coulomb step (rigid-plastic: the slip torque from the first moving point) came back ok
// with G "determined" as 1e8-1e9 Pa, interval [0, 2e21]. Protects UndeterminedIntervals and
// TwistSummary::stick (torsion_judge.cc): an interval of G over ten decades, or a profile that does not
// close, or no point in the stick region, is "not determined", never ok.
TEST(StabilityRegression, CoulombStepIsNotOk) {
  for (unsigned seed : {369268665u, 2338637133u, 1364054387u}) {
    const auto r = ExpectHonest(WrongPhysicsScene(Physics::kCoulombStep, Base(seed), 300),
                                "Coulomb step seed " + std::to_string(seed), true);
    EXPECT_TRUE(r.FindNotDetermined("G") != nullptr) << "Coulomb step seed " << seed << ": G not reported as not determined";
  }
}

// §5: data barely leaving stick (x_max 0.01): mu 5-8x low with a tight interval, no warning.
// Protects the profile intervals near stick and JudgeStickMu (torsion_judge.cc): an ok fit's
// interval holds mu, or mu is not determined (status not ok).
TEST(StabilityRegression, NearStickIsHonest) {
  for (unsigned seed : {3052027769u, 3455312296u, 511361082u})
    ExpectHonest(RampScene(Base(seed), 0.01, 0.2, 300), "ramp x_max 0.01 seed " + std::to_string(seed));
}

// §5: a quarter oscillation of 10 points: G 2.5-3.5x low, interval missing by far. Protects
// kMinPointsPerParameter and the failed-profile rule (torsion_judge.cc).
TEST(StabilityRegression, FewPointsAreHonest) {
  for (unsigned seed : {2633494381u, 664125913u, 45773527u})
    ExpectHonest(QuarterScene(Base(seed), 4.75, 1.0, 10), "quarter osc. 10 points seed " + std::to_string(seed));
}

// §2 (fixed in 1aecba6): a ramp at omega 3.6 rad/s recorded with its rest before the twist
// ended in a local minimum (G -97 %, ok, tight interval, 60/60 fits of the map): the data start
// took the points at rest as part of the curve, so the viscous jump share was wrong and no
// restart ran. Protects DataStarts' (torsion_starts.cc) skipping of the rest points: the fit is ok and right.
TEST(StabilityRegression, ViscousJumpWithRestFindsTheTruth) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto r = ExpectHonest(RampScene(Rest(Base(seed)), 4.75, 3.6, 300), "ramp omega 3.6 with rest seed " + std::to_string(seed));
    EXPECT_EQ(r.status, "ok") << seed;
    const Verdict v = Judge(r, {RampScene(Rest(Base(seed)), 4.75, 3.6, 300)}, kTruth);
    // G within a factor 1.5 (its interval is +-20 % here; the local minimum had G 35x low).
    EXPECT_LT(std::fabs(std::log(v.est[1] / kTruth.G)), std::log(1.5)) << "seed " << seed << ": " << v.Describe();
  }
}

// The failed-profile rule must not fire on a numerical refit failure near the estimate: on a
// clean slow ramp (0.05 rad/s, viscous moment 1.4 % of the plateau, --model viscoelastic, the
// coverage study's scene) eta runs to 0 in G's profile refits, which fail next to the estimate;
// with every failed profile counted as "not determined" 15 of 40 such fits came out not ok.
// Protects ProfileWentFar (torsion_judge.cc).
TEST(StabilityRegression, SlowRampWithEtaNearZeroStaysOk) {
  TorsionFitOptions o = CliDefaults();
  o.model = analysis::ModelChoice::kViscoelastic;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const TorsionTest t = RampScene(Base(seed, 0.02), 4.75, 0.05, 300);
    const auto r = ExpectHonest(t, "slow ramp seed " + std::to_string(seed), false, o);
    EXPECT_EQ(r.status, "ok") << "slow ramp seed " << seed << ": " << (r.warnings.empty() ? "" : r.warnings.back());
  }
}

// The other side of the failed-profile rule: a 20-point ramp (the map's "ramp n 20", seed
// 553133873, 3 points at rest) whose G profile refit fails at G = 3.5e13, seven decades above the
// estimate, while the Wald interval looks fine: without the rule the fit came back ok with a mu
// interval that missed the truth (the map's mu coverage 84 -> 83 % in that cell). Protects
// ProfileWentFar's factor-10 test on ParameterResult::profile_failure (torsion_judge.cc).
TEST(StabilityRegression, AProfileThatFailsFarAwayIsNotDetermined) {
  Scene s = Base(553133873u);
  s.rest_points = 3;
  const auto r = ExpectHonest(RampScene(s, 4.75, 0.2, 20), "ramp n 20 seed 553133873");
  EXPECT_EQ(r.status, "not_identifiable");
  const auto* g = r.FindNotDetermined("G");
  ASSERT_NE(g, nullptr) << "G not reported as not determined";
  EXPECT_NE(g->reason.find("profile does not close within a factor 10"), std::string::npos) << g->reason;
  ASSERT_TRUE(r.core.parameter("G").profile_failure.has_value());
  ASSERT_TRUE(r.core.parameter("G").profile_failure->stopped_at.has_value());
  EXPECT_GT(*r.core.parameter("G").profile_failure->stopped_at, 1e3 * r.core.parameter("G").value);
}

// §6: a dropped eta is not a measured 0: it is reported as not determined (no value), and so is
// eta/G; the clean unloading seeds of DroppedEtaDoesNotBiasG keep eta. Protects the
// not_determined list (torsion_fit.h) that the JSON, the table and the plot read.
TEST(StabilityRegression, DroppedEtaIsNotDetermined) {
  Scene s = Rest(Base(5));
  const auto r = FitTorsion({RampScene(s, 4.75, 0.0, 300)}, CliDefaults());  // static: no viscous term
  ASSERT_EQ(r.model_name, "elastic");
  const auto* nd = r.FindNotDetermined("eta");
  ASSERT_NE(nd, nullptr);
  EXPECT_FALSE(nd->has_value);
  EXPECT_FALSE(nd->reason.empty());
  EXPECT_FALSE(std::isfinite(r.time_constant.value)) << r.time_constant.value;
  const nlohmann::ordered_json j = analysis::ToJson(r, {"x"});
  const auto& eta = j["parameters"]["eta"];
  EXPECT_FALSE(eta.contains("value"));
  EXPECT_FALSE(eta.contains("ci95"));
  EXPECT_EQ(eta["status"], "not_determined");
  EXPECT_TRUE(eta.contains("reason"));
  EXPECT_FALSE(j["derived"]["time_constant_s"].contains("value"));
  for (unsigned seed : {949557703u, 2105708902u}) {  // the unloading seeds: eta kept, G covered
    TorsionFitOptions o = CliDefaults();
    o.branch = analysis::BranchMode::kUnloading;
    const auto u = FitTorsion({UnloadingScene(Base(seed), 3.0, 1.0, 300)}, o);
    EXPECT_EQ(u.model_name, "viscoelastic") << seed << ": " << u.model_reason;
  }
}

}  // namespace
}  // namespace twistfit::testing
