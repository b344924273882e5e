// Fits of synthetic torsion tests with known truth (the exact model, seeded noise): recovery,
// the identifiability report, model choice, Hertz, priors, joint fits and Masing branches.
// The statistical calibration of the intervals over many replicates is the coverage study
// (scripts/coverage_study.sh); here single seeded replicates are checked against a fixed
// number of standard errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "synthetic.h"
#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/common/error.h"

namespace twistfit::analysis {
namespace {

using testing::kP;
using testing::kTruth;
using testing::QuarterPeriod;
using testing::Ramp;

// A single replicate lands within 4 standard errors of the truth with probability 0.99994.
constexpr double kSeWithin = 4;
// Noise-free data: the optimum is the truth up to the solver tolerance and rounding.
constexpr double kNoiseFreeRel = 1e-7;
constexpr double kPlateau = 0.0159;  // N.m, seed Fig. 3

const fit::ParameterResult& Param(const TorsionFitResult& r, const std::string& name) { return r.core.parameter(name); }

void ExpectWithinSe(const TorsionFitResult& r, const std::string& name, double truth) {
  const auto& p = Param(r, name);
  ASSERT_TRUE(p.standard_error.has_value()) << name;
  EXPECT_LT(std::fabs(p.value - truth), kSeWithin * *p.standard_error)
      << name << " = " << p.value << " +- " << *p.standard_error << ", truth " << truth;
  ASSERT_TRUE(p.ci.has_value()) << name;
  EXPECT_LT(p.ci->lower, p.value);
  EXPECT_GT(p.ci->upper, p.value);
}

TorsionFitOptions WithA(double a) {
  TorsionFitOptions o;
  o.a.fixed = a;
  return o;
}

TEST(TorsionFit, NoiseFreeRampRecoversTheTruth) {
  TorsionFitOptions o = WithA(kTruth.a);
  o.model = ModelChoice::kViscoelastic;
  const auto r = FitTorsion({Ramp(kTruth, 0.1, 0.3, 300, 0.0, 1)}, o);
  ASSERT_TRUE(r.usable()) << r.core.message;
  EXPECT_NEAR(Param(r, "mu").value, kTruth.mu, kNoiseFreeRel * kTruth.mu);
  EXPECT_NEAR(Param(r, "G").value, kTruth.G, kNoiseFreeRel * kTruth.G);
  EXPECT_NEAR(Param(r, "eta").value, kTruth.eta, 1e-5 * kTruth.eta);
}

class NoiseLevels : public ::testing::TestWithParam<double> {};

TEST_P(NoiseLevels, RampAndOscillationRecoverTheTruthWithinTheirIntervals) {
  const double sigma = GetParam() * kPlateau;
  for (int kind = 0; kind < 2; ++kind) {
    const TorsionTest t = kind == 0 ? Ramp(kTruth, 0.2, 0.3, 300, sigma, 7) : QuarterPeriod(kTruth, 0.3, 1.0, 300, sigma, 7);
    TorsionFitOptions o = WithA(kTruth.a);
    o.model = ModelChoice::kViscoelastic;
    const auto r = FitTorsion({t}, o);
    ASSERT_EQ(r.status, "ok") << r.core.message;
    ExpectWithinSe(r, "mu", kTruth.mu);
    ExpectWithinSe(r, "G", kTruth.G);
    ExpectWithinSe(r, "eta", kTruth.eta);
    EXPECT_NEAR(r.core.sigma, sigma, 0.15 * sigma);  // 300 points: s/sigma has sd ~ 4 %
    ASSERT_TRUE(r.torque_max.ci.has_value());
    EXPECT_LT(std::fabs(r.torque_max.value - 3 * std::numbers::pi / 16 * kTruth.mu * kP * kTruth.a),
              kSeWithin * *r.torque_max.standard_error);
  }
}

INSTANTIATE_TEST_SUITE_P(PercentOfPlateau, NoiseLevels, ::testing::Values(0.002, 0.01, 0.03));

TEST(TorsionFit, FreeContactRadiusIsReportedNotIdentifiable) {
  TorsionFitOptions o;
  o.a_min = 4e-3;
  o.a_max = 7e-3;
  o.model = ModelChoice::kViscoelastic;
  const auto r = FitTorsion({Ramp(kTruth, 0.2, 0.3, 300, 0.005 * kPlateau, 3)}, o);
  EXPECT_EQ(r.status, "not_identifiable");
  ASSERT_TRUE(r.a_reference.has_value());
  EXPECT_NEAR(*r.a_reference, std::sqrt(4e-3 * 7e-3), 1e-15);
  // The three combinations are determined and match the truth.
  const double Mmax = 3 * std::numbers::pi / 16 * kTruth.mu * kP * kTruth.a;
  const double S0 = 16.0 / 3 * kTruth.G * std::pow(kTruth.a, 3);
  EXPECT_LT(std::fabs(r.torque_max.value - Mmax), kSeWithin * *r.torque_max.standard_error);
  EXPECT_LT(std::fabs(r.stiffness0.value - S0), kSeWithin * *r.stiffness0.standard_error);
  EXPECT_LT(std::fabs(r.time_constant.value - kTruth.eta / kTruth.G), kSeWithin * *r.time_constant.standard_error);
  // The range of mu over a in [4, 7] mm is mu(a) = (mu a)/a.
  bool found = false;
  for (const auto& rg : r.ranges) {
    if (rg.name != "mu") continue;
    found = true;
    const double mua = Param(r, "mu").value * *r.a_reference;
    EXPECT_NEAR(rg.lo, mua / 7e-3, 1e-12);
    EXPECT_NEAR(rg.hi, mua / 4e-3, 1e-12);
    EXPECT_LT(rg.lo, kTruth.mu);
    EXPECT_GT(rg.hi, kTruth.mu);
  }
  EXPECT_TRUE(found);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("--a-sd"), std::string::npos);
}

TEST(TorsionFit, StaticRampChoosesTheElasticModelAndSaysEtaIsUndetermined) {
  model::Params elastic = kTruth;
  elastic.eta = 0;
  const auto r = FitTorsion({Ramp(elastic, 0.0, 0.3, 200, 0.005 * kPlateau, 4)}, WithA(kTruth.a));
  EXPECT_EQ(r.status, "ok");
  EXPECT_EQ(r.model_name, "elastic");
  EXPECT_NE(r.model_reason.find("static ramp"), std::string::npos);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_EQ(r.warnings[0], "eta is not determined: the twist rate is zero at every point (static ramp)");
  EXPECT_EQ(Param(r, "eta").status, fit::ParameterStatus::kFixed);
  ExpectWithinSe(r, "mu", kTruth.mu);
}

TEST(TorsionFit, AutoModelKeepsTheViscousTermOnlyWhenTheDataSupportIt) {
  model::Params elastic = kTruth;
  elastic.eta = 0;
  const auto re = FitTorsion({Ramp(elastic, 0.2, 0.3, 300, 0.01 * kPlateau, 5)}, WithA(kTruth.a));
  EXPECT_EQ(re.model_name, "elastic") << re.model_reason;
  const auto rv = FitTorsion({Ramp(kTruth, 0.2, 0.3, 300, 0.002 * kPlateau, 5)}, WithA(kTruth.a));
  EXPECT_EQ(rv.model_name, "viscoelastic") << rv.model_reason;
  EXPECT_NE(rv.model_reason.find("AICc lower by"), std::string::npos);
}

TEST(TorsionFit, SeriesIsChosenWhereItsErrorIsBelowTheNoise) {
  // Twist up to x ~ 0.01: the series' error (< 0.1 % there) is far below 2 % noise.
  const double beta_scale = kTruth.mu * kP / (kTruth.G * kTruth.a * kTruth.a);
  const auto r = FitTorsion({Ramp(kTruth, 0.0, 0.01 * beta_scale, 100, 0.02 * 0.05 * kPlateau, 6)}, WithA(kTruth.a));
  EXPECT_EQ(r.evaluator, model::Evaluator::kSeries) << r.model_reason;
  EXPECT_NE(r.model_reason.find("series used"), std::string::npos);
  // Into the plateau the series is never chosen.
  const auto r2 = FitTorsion({Ramp(kTruth, 0.0, 0.3, 100, 0.02 * kPlateau, 6)}, WithA(kTruth.a));
  EXPECT_EQ(r2.evaluator, model::Evaluator::kFast);
}

TEST(TorsionFit, HertzWithAnIndependentModulusMakesEveryParameterIdentifiable) {
  HertzTie h;
  h.R = 0.035;
  h.Estar = 5e6;
  model::Params p = kTruth;
  p.a = std::cbrt(3 * kP * h.R / (4 * h.Estar));
  TorsionFitOptions o;
  o.hertz = h;
  o.model = ModelChoice::kViscoelastic;
  const auto r = FitTorsion({Ramp(p, 0.2, 0.3, 300, 0.005 * kPlateau, 8)}, o);
  ASSERT_EQ(r.status, "ok") << r.core.message;
  ExpectWithinSe(r, "mu", p.mu);
  ExpectWithinSe(r, "G", p.G);
  ExpectWithinSe(r, "eta", p.eta);
}

TEST(TorsionFit, HertzWithTheModulusFromGLeavesMuAndGConfounded) {
  // a ~ G^(-1/3) makes M a function of mu G^(-1/3) only (torsion_fit.h): the engine's singular
  // values must find that direction and name both parameters.
  const HertzTie h{0.035, 0.3, 0};
  model::Params p = kTruth;
  p.a = std::cbrt(3 * kP * h.R * (1 - h.nu) / (8 * p.G));
  TorsionFitOptions o;
  o.hertz = h;
  o.model = ModelChoice::kViscoelastic;
  const auto r = FitTorsion({Ramp(p, 0.2, 0.3, 300, 0.005 * kPlateau, 8)}, o);
  EXPECT_EQ(r.status, "not_identifiable") << r.core.message;
  ASSERT_FALSE(r.core.identifiability.null_directions.empty());
  const auto& names = r.core.identifiability.null_directions[0].names;
  EXPECT_NE(std::find(names.begin(), names.end(), "mu"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "G"), names.end());
}

TEST(TorsionFit, MeasuredRadiusWithUncertaintyIsAPrior) {
  // No torque offset here: with one, mu trades against it along the plateau and the comparison
  // of the radius' share in mu's uncertainty would be lost.
  TorsionFitOptions o;
  o.a_prior_mean = 5.1e-3;
  o.a_prior_sd = 0.3e-3;
  o.model = ModelChoice::kViscoelastic;
  o.torque_offset = TorsionFitOptions::Offset::kNone;
  const auto t = Ramp(kTruth, 0.2, 0.3, 300, 0.005 * kPlateau, 9);
  const auto r = FitTorsion({t}, o);
  ASSERT_TRUE(r.usable()) << r.core.message;
  EXPECT_EQ(Param(r, "a").status, fit::ParameterStatus::kPrior);
  TorsionFitOptions of = WithA(5.1e-3);
  of.torque_offset = TorsionFitOptions::Offset::kNone;
  const auto fixed = FitTorsion({t}, of);
  // The radius' uncertainty (6 %) dominates mu's: its interval is far wider than with a fixed.
  EXPECT_GT(*Param(r, "mu").standard_error, 5 * *Param(fixed, "mu").standard_error);
  ExpectWithinSe(r, "mu", kTruth.mu);
}

TEST(TorsionFit, TwoSpeedsJointlyPinDownEta) {
  TorsionFitOptions o = WithA(kTruth.a);
  o.model = ModelChoice::kViscoelastic;
  const double sigma = 0.01 * kPlateau;
  const auto one = FitTorsion({Ramp(kTruth, 0.05, 0.3, 300, sigma, 10)}, o);
  const auto two = FitTorsion({Ramp(kTruth, 0.05, 0.3, 300, sigma, 10), Ramp(kTruth, 0.4, 0.3, 300, sigma, 11)}, o);
  ASSERT_TRUE(two.usable()) << two.core.message;
  EXPECT_EQ(two.core.n, 600);
  EXPECT_LT(*Param(two, "eta").standard_error, 0.5 * *Param(one, "eta").standard_error);
  ExpectWithinSe(two, "eta", kTruth.eta);
}

TEST(TorsionFit, PerTestParametersInAJointFit) {
  TorsionFitOptions o = WithA(kTruth.a);
  o.model = ModelChoice::kViscoelastic;
  o.per_test = {"mu"};
  model::Params other = kTruth;
  other.mu = 0.35;
  const auto r = FitTorsion({Ramp(kTruth, 0.2, 0.3, 200, 0.005 * kPlateau, 12), Ramp(other, 0.2, 0.3, 200, 0.005 * kPlateau, 13)}, o);
  ASSERT_TRUE(r.usable()) << r.core.message;
  ExpectWithinSe(r, "mu_1", 0.27);
  ExpectWithinSe(r, "mu_2", 0.35);
  ExpectWithinSe(r, "G", kTruth.G);
}

TEST(TorsionFit, UnloadingBranchFromATurningPointFollowsMasing) {
  // Load to 0.2 rad, then record only the unloading branch (it starts at the turning point).
  std::vector<double> beta, omega;
  // The twist rate passes through zero at the turning point, as a measured one does.
  for (int i = 0; i <= 200; ++i) beta.push_back(0.2 * i / 200), omega.push_back(i < 200 ? 0.1 : 0.0);
  for (int i = 199; i >= -200; --i) beta.push_back(0.2 * i / 200), omega.push_back(-0.1);
  std::vector<model::Moment> m(beta.size());
  model::PredictHistory(kTruth, kP, beta, omega, model::Evaluator::kExact, m);
  TorsionTest t;
  std::mt19937_64 rng(14);
  std::normal_distribution<double> noise(0, 0.005 * kPlateau);
  for (std::size_t i = 200; i < beta.size(); ++i) {
    t.beta_rad.push_back(beta[i]);
    t.omega_rad_s.push_back(omega[i]);
    t.P_N.push_back(kP);
    t.torque_Nm.push_back(m[i].total + noise(rng));
  }
  TorsionFitOptions o = WithA(kTruth.a);
  o.model = ModelChoice::kViscoelastic;
  o.branch = BranchMode::kUnloading;  // only the user says that a record starts at a turning point
  const auto r = FitTorsion({t}, o);
  ASSERT_TRUE(r.usable()) << r.core.message;
  ASSERT_EQ(r.branches.size(), 1u);
  EXPECT_EQ(r.branches[0].kind, "masing");
  ExpectWithinSe(r, "mu", kTruth.mu);
  ExpectWithinSe(r, "G", kTruth.G);
  ExpectWithinSe(r, "eta", kTruth.eta);
  ExpectWithinSe(r, "torque0", m[200].elastic);
}

TEST(TorsionFit, ContradictoryRadiusOptionsAreUsageErrors) {
  TorsionFitOptions o = WithA(5e-3);
  o.hertz = HertzTie{0.035, 0.3, 0};
  EXPECT_THROW(FitTorsion({Ramp(kTruth, 0.2, 0.3, 50, 0, 1)}, o), UsageError);
  TorsionFitOptions o2;
  o2.a_prior_sd = 1e-4;
  EXPECT_THROW(FitTorsion({Ramp(kTruth, 0.2, 0.3, 50, 0, 1)}, o2), UsageError);
  EXPECT_THROW(FitTorsion({Ramp(kTruth, 0.2, 0.3, 4, 0, 1)}, WithA(5e-3)), UsageError);
}

}  // namespace
}  // namespace twistfit::analysis
