// twistfit_coverage_study — Monte-Carlo coverage of the torsion fit's confidence intervals
// (issue 4). Not a unit test: it prints a markdown report (scripts/coverage_study.sh writes it
// to data/figures/coverage.md).
//
// Truth: the seed's Fig. 3 parameters (../shared/docs/model.md), mu = 0.27, G = 3.42 MPa, eta = 6658 Pa s,
// a = 5 mm, P = 20.05 N. The contact radius is given (options.a.fixed = truth, the CLI's --a 5mm)
// so that mu, G, eta are identifiable; the model is forced viscoelastic.
// Experiments (each `--points` points, data made with the exact evaluator):
//   ramp — constant rate omega = 0.05 rad/s, beta = 0 .. 0.3 rad;
//   osc  — a quarter period of beta = A sin(2 pi f t), A = 0.3 rad, f = 1 Hz, t = 0 .. 1/(4f):
//          omega = dbeta/dt falls from 2 pi f A = 1.88 rad/s to 0, so the viscous moment
//          eta omega a^3 f'(x) is about half the plateau at the start;
//   joint — both tests of the same replicate fitted together (shared mu, G, eta).
// Noise: i.i.d. Gaussian with sigma = sigma_frac * plateau (3 pi/16 mu P a = 15.9 mN m), and
// AR(1) e_i = rho e_{i-1} + sqrt(1 - rho^2) sigma z_i (stationary start: the same marginal sigma),
// restarted for each test. Every replicate's data are fitted with four interval settings of the
// engine (Wald / profile x AR(1) correction kAuto / kNone); the data are shared (paired).
// Coverage of mu, G, eta (FitResult::parameters[k].ci) and of the derived quantities
// (result.torque_max / stiffness0 / time_constant .ci) with the binomial standard error
// sqrt(p (1 - p) / N). A failed fit or a missing interval counts as not covering.
//
// Reproducible: replicate r's data come from a generator seeded with (seed, r, noise, test) only,
// so the report does not depend on --threads (std::normal_distribution is libstdc++'s: the same
// seed gives the same numbers with the same standard library).
//
// Usage: twistfit_coverage_study [--replicates N] [--seed S] [--threads T] [--sigma F]
//                                [--rho R] [--points N] [--level L] [--no-progress]
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "study_pool.h"
#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/common/heap.h"
#include "twistfit/model/torsion.h"

namespace {

using twistfit::analysis::FitTorsion;
using twistfit::analysis::ModelChoice;
using twistfit::analysis::TorsionFitOptions;
using twistfit::analysis::TorsionFitResult;
using twistfit::analysis::TorsionTest;
namespace fit = twistfit::fit;
namespace model = twistfit::model;

constexpr double kPi = std::numbers::pi;
const model::Params kTruth{0.27, 3.42e6, 6658.0, 5e-3};
constexpr double kP = 20.05;

struct Config {
  int replicates = 1000;
  std::uint64_t seed = 20261213;
  int threads = 0;  // 0: std::thread::hardware_concurrency()
  double sigma_frac = 0.02;
  double rho = 0.9;
  int points = 300;
  double level = 0.95;
  bool progress = true;
  // Experiments.
  double ramp_omega = 0.05, ramp_beta_max = 0.3;
  double osc_A = 0.3, osc_f = 1.0;
};

enum Design { kRamp, kOsc, kJoint, kNumDesigns };
const char* kDesignName[kNumDesigns] = {"ramp", "oscillation", "joint (ramp + oscillation)"};
enum Noise { kIid, kAr1, kNumNoise };

struct Method {
  const char* label;
  fit::IntervalMethod interval;
  fit::AutocorrelationCorrection ac;
};
constexpr int kNumMethods = 4;
const Method kMethods[kNumMethods] = {
    {"Wald, AR(1) auto (default)", fit::IntervalMethod::kWald, fit::AutocorrelationCorrection::kAuto},
    {"profile, AR(1) auto", fit::IntervalMethod::kProfile, fit::AutocorrelationCorrection::kAuto},
    {"Wald, no correction", fit::IntervalMethod::kWald, fit::AutocorrelationCorrection::kNone},
    {"profile, no correction", fit::IntervalMethod::kProfile, fit::AutocorrelationCorrection::kNone},
};

constexpr int kNumQ = 6;
const char* kQName[kNumQ] = {"mu", "G", "eta", "M_max", "S0", "tau"};
double Truth(int q) {
  switch (q) {
    case 0: return kTruth.mu;
    case 1: return kTruth.G;
    case 2: return kTruth.eta;
    case 3: return model::FullSlipTorque(kTruth.mu, kP, kTruth.a);
    case 4: return model::InitialStiffness(kTruth.G, kTruth.a);
    default: return kTruth.eta / kTruth.G;
  }
}

enum Outcome : unsigned char { kCovered, kBelow, kAbove, kNoInterval };

// One fit of one replicate.
struct FitRecord {
  bool ok = false;        // status "ok"
  bool corrected = false;  // the AR(1) effective sample size was applied
  bool all_virgin = true;  // every test's branch was detected as virgin loading
  bool eta_at_bound = false;
  double rho = NAN, sigma = NAN;
  // The derived quantities' interval recomputed with the t quantile the engine uses for the
  // parameters (dof' = floor(n_eff) - p under the AR(1) correction, else dof).
  unsigned char derived_tdof[3] = {kNoInterval, kNoInterval, kNoInterval};
  unsigned char outcome[kNumQ] = {kNoInterval, kNoInterval, kNoInterval, kNoInterval, kNoInterval, kNoInterval};
  double estimate[kNumQ] = {NAN, NAN, NAN, NAN, NAN, NAN};
  double se[kNumQ] = {NAN, NAN, NAN, NAN, NAN, NAN};
};

struct Replicate {
  FitRecord fits[kNumDesigns][kNumNoise][kNumMethods];
};

std::vector<double> NoiseSeries(std::mt19937_64& rng, int n, double sigma, double rho) {
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<double> e(static_cast<std::size_t>(n));
  const double innovation = sigma * std::sqrt(1 - rho * rho);
  double prev = sigma * z(rng);  // stationary start
  e[0] = prev;
  for (int i = 1; i < n; ++i) e[i] = prev = rho * prev + innovation * z(rng);
  return e;
}

TorsionTest MakeTest(const Config& c, Design d, const std::vector<double>& noise) {
  TorsionTest t;
  const int n = c.points;
  const double w = 2 * kPi * c.osc_f;
  t.source = d == kRamp ? "synthetic ramp" : "synthetic oscillation";
  for (int i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / (n - 1);
    double time, beta, omega;
    if (d == kRamp) {
      beta = c.ramp_beta_max * u;
      omega = c.ramp_omega;
      time = beta / omega;
    } else {
      time = 0.25 / c.osc_f * u;
      beta = c.osc_A * std::sin(w * time);
      omega = c.osc_A * w * std::cos(w * time);
    }
    t.time_s.push_back(time);
    t.beta_rad.push_back(beta);
    t.omega_rad_s.push_back(omega);
    t.P_N.push_back(kP);
    t.torque_Nm.push_back(model::TwistMoment(kTruth, kP, beta, omega, model::Evaluator::kExact).total + noise[i]);
  }
  return t;
}

unsigned char Classify(const std::optional<fit::Interval>& ci, double truth) {
  if (!ci) return kNoInterval;
  if (ci->upper < truth) return kBelow;
  if (ci->lower > truth) return kAbove;
  return kCovered;
}

FitRecord FitOne(const std::vector<TorsionTest>& tests, const Method& m, const Config& c) {
  FitRecord rec;
  TorsionFitOptions o;
  o.a.fixed = kTruth.a;
  o.model = ModelChoice::kViscoelastic;
  o.engine.interval_method = m.interval;
  o.engine.autocorrelation = m.ac;
  o.engine.confidence_level = c.level;
  o.engine.seed = c.seed;
  TorsionFitResult r;
  try {
    r = FitTorsion(tests, o);
  } catch (const std::exception&) {
    return rec;
  }
  for (const auto& b : r.branches) rec.all_virgin = rec.all_virgin && b.kind == twistfit::analysis::BranchKind::kVirgin;
  rec.ok = r.status == "ok";
  rec.corrected = r.core.residual_diagnostics.correction == twistfit::fit::Correction::kEffectiveSampleSize;
  rec.rho = r.core.residual_diagnostics.lag1_autocorrelation;
  rec.sigma = r.core.sigma;
  const char* names[3] = {"mu", "G", "eta"};
  for (int q = 0; q < 3; ++q) {
    const fit::ParameterResult* p = nullptr;
    for (const auto& pr : r.core.parameters)
      if (pr.name == names[q]) p = &pr;
    if (p == nullptr) continue;
    rec.estimate[q] = p->value;
    if (q == 2) rec.eta_at_bound = p->status == fit::ParameterStatus::kAtBound;
    if (p->standard_error) rec.se[q] = *p->standard_error;
    if (rec.ok) rec.outcome[q] = Classify(p->ci, Truth(q));
  }
  const twistfit::analysis::DerivedQuantity* dq[3] = {&r.torque_max, &r.stiffness0, &r.time_constant};
  for (int k = 0; k < 3; ++k) {
    rec.estimate[3 + k] = dq[k]->value;
    if (dq[k]->standard_error) rec.se[3 + k] = *dq[k]->standard_error;
    if (rec.ok) rec.outcome[3 + k] = Classify(dq[k]->ci, Truth(3 + k));
    if (rec.ok && dq[k]->standard_error) {
      const auto& diag = r.core.residual_diagnostics;
      const double dof = rec.corrected ? std::floor(diag.effective_n) - r.core.p : r.core.dof;
      const double t = fit::StudentTQuantile(0.5 + c.level / 2, std::max(1.0, dof));
      const double se = *dq[k]->standard_error;
      rec.derived_tdof[k] = Classify(fit::Interval{dq[k]->value - t * se, dq[k]->value + t * se, false}, Truth(3 + k));
    }
  }
  return rec;
}

void RunReplicate(const Config& c, int rep, Replicate* out) {
  const double sigma = c.sigma_frac * Truth(3);
  for (int nz = 0; nz < kNumNoise; ++nz) {
    std::vector<TorsionTest> tests;
    for (int d = kRamp; d <= kOsc; ++d) {
      std::seed_seq seq{static_cast<std::uint32_t>(c.seed), static_cast<std::uint32_t>(c.seed >> 32),
                        static_cast<std::uint32_t>(rep), static_cast<std::uint32_t>(nz),
                        static_cast<std::uint32_t>(d)};
      std::mt19937_64 rng(seq);
      const auto e = NoiseSeries(rng, c.points, sigma, nz == kAr1 ? c.rho : 0.0);
      tests.push_back(MakeTest(c, static_cast<Design>(d), e));
    }
    for (int d = 0; d < kNumDesigns; ++d) {
      std::vector<TorsionTest> set;
      if (d == kRamp || d == kJoint) set.push_back(tests[0]);
      if (d == kOsc || d == kJoint) set.push_back(tests[1]);
      for (int m = 0; m < kNumMethods; ++m) out->fits[d][nz][m] = FitOne(set, kMethods[m], c);
    }
  }
}

using twistfit::studies::Median;

// Robust sd: 1.4826 x the median absolute deviation (a few wild estimates do not dominate it).
double RobustSd(const std::vector<double>& v) {
  const double m = Median(v);
  std::vector<double> dev;
  for (double x : v)
    if (std::isfinite(x)) dev.push_back(std::fabs(x - m));
  return 1.4826 * Median(dev);
}

std::string Pct(double p, int n) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f ± %.1f", 100 * p, 100 * std::sqrt(p * (1 - p) / n));
  return buf;
}

std::string Fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

void Usage() {
  std::fprintf(stderr,
               "usage: twistfit_coverage_study [--replicates N] [--seed S] [--threads T] [--sigma F]\n"
               "                               [--rho R] [--points N] [--level L] [--no-progress]\n"
               "  --sigma F   noise sd as a fraction of the plateau torque (default 0.02)\n");
}

bool ParseArgs(int argc, char** argv, Config* c) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--no-progress") {
      c->progress = false;
      continue;
    }
    if (a == "-h" || a == "--help") return false;
    if (!(v = value())) return false;
    char* end = nullptr;
    if (a == "--replicates") c->replicates = static_cast<int>(std::strtol(v, &end, 10));
    else if (a == "--seed") c->seed = std::strtoull(v, &end, 10);
    else if (a == "--threads") c->threads = static_cast<int>(std::strtol(v, &end, 10));
    else if (a == "--sigma") c->sigma_frac = std::strtod(v, &end);
    else if (a == "--rho") c->rho = std::strtod(v, &end);
    else if (a == "--points") c->points = static_cast<int>(std::strtol(v, &end, 10));
    else if (a == "--level") c->level = std::strtod(v, &end);
    else return false;
    if (end == v || *end != '\0') return false;
  }
  return c->replicates >= 1 && c->points >= 10 && c->sigma_frac > 0 && c->rho >= 0 && c->rho < 1 &&
         c->level > 0 && c->level < 1 && c->threads >= 0;
}

}  // namespace

int main(int argc, char** argv) {
  twistfit::KeepFreedMemory();  // many fits in a row (twistfit/common/heap.h)
  twistfit::fit::QuietSolverLog();
  Config c;
  if (!ParseArgs(argc, argv, &c)) {
    Usage();
    return 2;
  }
  const int N = c.replicates;
  std::vector<Replicate> reps(static_cast<std::size_t>(N));
  int threads = 0;
  const double elapsed = twistfit::studies::RunPool(
      N, c.threads, c.progress, "coverage study", "replicates", [&](int r) { RunReplicate(c, r, &reps[r]); }, &threads);

  // ------------------------------------------------------------------------------------------
  const double sigma = c.sigma_frac * Truth(3);
  const double lv = 100 * c.level;
  std::printf("## Coverage of the torsion fit's %.0f %% intervals\n\n", lv);
  std::printf(
      "`twistfit_coverage_study --replicates %d --seed %llu --sigma %g --rho %g --points %d` "
      "(scripts/coverage_study.sh). Truth: seed Fig. 3, mu = %g, G = %g Pa, eta = %g Pa s, a = %g m "
      "(given: `--a 5mm`), P = %g N; model forced viscoelastic; evaluator chosen by the fit.\n",
      N, static_cast<unsigned long long>(c.seed), c.sigma_frac, c.rho, c.points, kTruth.mu, kTruth.G, kTruth.eta,
      kTruth.a, kP);
  std::printf(
      "Tests (%d points each, data from the exact evaluator): **ramp** omega = %g rad/s, beta = 0..%g rad; "
      "**oscillation** beta = %g sin(2 pi %g t), t = 0..%g s (omega %.3g -> 0 rad/s); **joint** = both tests of "
      "a replicate fitted together. Noise sigma = %g of the plateau = %.3g N m; i.i.d., or AR(1) with rho = %g "
      "and the same marginal sigma.\n",
      c.points, c.ramp_omega, c.ramp_beta_max, c.osc_A, c.osc_f, 0.25 / c.osc_f, 2 * kPi * c.osc_f * c.osc_A,
      c.sigma_frac, sigma, c.rho);
  std::printf(
      "Cells: coverage in %% ± its binomial standard error sqrt(p(1-p)/N), N = %d; a failed fit or a missing "
      "interval counts as a miss. M_max, S0, tau are the derived quantities (torque_max, stiffness0, "
      "time_constant): their intervals are delta-method intervals from the engine's covariance for every "
      "interval method, so their profile rows repeat the Wald ones.\n\n",
      N);

  for (int d = 0; d < kNumDesigns; ++d)
    for (int nz = 0; nz < kNumNoise; ++nz) {
      std::printf("### %s, %s noise\n\n", kDesignName[d], nz == kIid ? "i.i.d." : ("AR(1) rho = " + Fmt("%g", c.rho)).c_str());
      std::printf("| intervals |");
      for (int q = 0; q < kNumQ; ++q) std::printf(" %s |", kQName[q]);
      std::printf(" fits ok | AR(1) corrected |\n|---|");
      for (int q = 0; q < kNumQ + 2; ++q) std::printf("---:|");
      std::printf("\n");
      for (int m = 0; m < kNumMethods; ++m) {
        std::printf("| %s |", kMethods[m].label);
        int ok = 0, corr = 0;
        for (int q = 0; q < kNumQ; ++q) {
          int cov = 0;
          for (const auto& r : reps) cov += r.fits[d][nz][m].outcome[q] == kCovered;
          std::printf(" %s |", Pct(static_cast<double>(cov) / N, N).c_str());
        }
        for (const auto& r : reps) ok += r.fits[d][nz][m].ok, corr += r.fits[d][nz][m].corrected;
        std::printf(" %.1f %% | %.1f %% |\n", 100.0 * ok / N, 100.0 * corr / N);
      }
      std::printf("\n");
    }

  // Requirement check (issue 4), on the point estimates of the coverage: no tuning.
  std::printf("### Requirement check\n\n| design | check | worst cell | result |\n|---|---|---|---|\n");
  for (int d = 0; d < kNumDesigns; ++d) {
    struct Check {
      int nz;
      int methods[2];
      double lo, hi;
      const char* text;
    };
    const Check checks[2] = {{kIid, {0, 1}, 0.93, 0.97, "i.i.d.: Wald and profile (default kAuto) in [93, 97] %"},
                             {kAr1, {0, 1}, 0.90, 1.0, "AR(1): corrected Wald and profile > 90 %"}};
    for (const auto& ch : checks) {
      // The worst cell: the farthest outside the band, else the farthest from the nominal level.
      double worst = NAN, worst_key = -1;
      std::string where;
      bool pass = true;
      for (int m : ch.methods)
        for (int q = 0; q < kNumQ; ++q) {
          if (m == 1 && q >= 3) continue;  // derived quantities: the same delta-method interval
          int cov = 0;
          for (const auto& r : reps) cov += r.fits[d][ch.nz][m].outcome[q] == kCovered;
          const double p = static_cast<double>(cov) / N;
          const double outside = p < ch.lo ? ch.lo - p : p > ch.hi ? p - ch.hi : 0;
          pass = pass && (ch.hi < 1 ? p >= ch.lo && p <= ch.hi : p > ch.lo);
          const double key = outside > 0 ? 1 + outside : std::fabs(p - c.level);
          if (key > worst_key) {
            worst_key = key, worst = p;
            where = std::string(m == 0 ? "Wald " : "profile ") + kQName[q];
          }
        }
      std::printf("| %s | %s | %s %.1f %% | %s |\n", kDesignName[d], ch.text, where.c_str(), 100 * worst,
                  pass ? "pass" : "**FAIL**");
    }
  }
  std::printf("\n");

  // Diagnostics: why a cell misses. Empirical sd of the estimates against the median reported SE,
  // bias, misses on each side.
  std::printf(
      "### Diagnostics\n\nsd/SE: robust empirical sd (1.4826 MAD) of the estimates over the replicates divided by the median "
      "reported standard error (Wald, AR(1) auto); near 1 when the SE is right. bias: median of estimate/truth - 1. "
      "below/above: %% of the default (Wald, AR(1) auto) intervals lying entirely below / above the truth. "
      "virgin: %% of fits whose branches were all detected as virgin loading (the truth for every test). rho^: median lag-1 "
      "autocorrelation of the residuals. eta at bound: %% of fits with eta at its lower bound (1e-6 Pa s; status at_bound, "
      "one-sided interval).\n\n");
  std::printf("| design | noise | virgin | eta at bound | rho^ | s/sigma |");
  for (int q = 0; q < kNumQ; ++q) std::printf(" %s sd/SE, bias, below/above |", kQName[q]);
  std::printf("\n|---|---|---:|---:|---:|---:|");
  for (int q = 0; q < kNumQ; ++q) std::printf("---|");
  std::printf("\n");
  for (int d = 0; d < kNumDesigns; ++d)
    for (int nz = 0; nz < kNumNoise; ++nz) {
      int virgin = 0, at_bound = 0;
      std::vector<double> rho, srat;
      for (const auto& r : reps) {
        const FitRecord& f = r.fits[d][nz][0];
        virgin += f.all_virgin;
        at_bound += f.eta_at_bound;
        rho.push_back(f.rho);
        srat.push_back(f.sigma / sigma);
      }
      std::printf("| %s | %s | %.1f %% | %.1f %% | %.3f | %.3f |", kDesignName[d], nz == kIid ? "i.i.d." : "AR(1)",
                  100.0 * virgin / N, 100.0 * at_bound / N, Median(rho), Median(srat));
      for (int q = 0; q < kNumQ; ++q) {
        std::vector<double> est, se, rel;
        int below = 0, above = 0;
        for (const auto& r : reps) {
          const FitRecord& f = r.fits[d][nz][0];
          est.push_back(f.estimate[q]);
          se.push_back(f.se[q]);
          rel.push_back(f.estimate[q] / Truth(q) - 1);
          below += f.outcome[q] == kBelow, above += f.outcome[q] == kAbove;
        }
        std::printf(" %.2f, %+.2g, %.1f/%.1f |", RobustSd(est) / Median(se), Median(rel), 100.0 * below / N,
                    100.0 * above / N);
      }
      std::printf("\n");
    }

  // What-if: the derived quantities' coverage (default method) (a) with the t quantile on the
  // engine's dof' instead of the plain dof, (b) tau over the fits where eta is interior only.
  std::printf(
      "\n### Derived quantities: what the misses come from\n\nDefault intervals (Wald, AR(1) auto). "
      "\"t(dof')\": the study recomputes value ± t se with the Student t on the degrees of freedom the engine "
      "uses for the parameters (floor(n_eff) - p under the AR(1) correction; the fit uses n - p for the derived "
      "quantities). \"tau, eta interior\": tau's coverage over the fits where eta is not at its bound (n = how many).\n\n");
  std::printf("| design | noise | M_max | M_max, t(dof') | S0 | S0, t(dof') | tau | tau, t(dof') | tau, eta interior |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int d = 0; d < kNumDesigns; ++d)
    for (int nz = 0; nz < kNumNoise; ++nz) {
      std::printf("| %s | %s |", kDesignName[d], nz == kIid ? "i.i.d." : "AR(1)");
      for (int k = 0; k < 3; ++k) {
        int cov = 0, cov_t = 0;
        for (const auto& r : reps) {
          const FitRecord& f = r.fits[d][nz][0];
          cov += f.outcome[3 + k] == kCovered;
          cov_t += f.derived_tdof[k] == kCovered;
        }
        std::printf(" %s | %s |", Pct(static_cast<double>(cov) / N, N).c_str(), Pct(static_cast<double>(cov_t) / N, N).c_str());
      }
      int interior = 0, cov_i = 0;
      for (const auto& r : reps) {
        const FitRecord& f = r.fits[d][nz][0];
        if (f.eta_at_bound) continue;
        ++interior;
        cov_i += f.outcome[5] == kCovered;
      }
      if (interior > 0)
        std::printf(" %s (n = %d) |\n", Pct(static_cast<double>(cov_i) / interior, interior).c_str(), interior);
      else
        std::printf(" - |\n");
    }
  std::printf("\n%d replicates x %d fits in %.0f s on %d threads.\n", N, int{kNumDesigns} * int{kNumNoise} * kNumMethods,
              elapsed, threads);
  return 0;
}
