// twistfit_fit_methods — speed against accuracy of whole torsion fits, per method (issue 13).
// Not a unit test: a study (scripts/fit_speed_accuracy.sh runs it and charts its CSV).
//
// Methods: evaluator (fast, exact, lubkin, series) x Jacobian (analytic, numeric) x solver
// setting (Levenberg-Marquardt or dogleg; Ceres given the m + 1 compressed residuals or all n
// rows, with DENSE_QR or DENSE_NORMAL_CHOLESKY; one start or 8 seeded starts) — the FitOptions
// knobs of twistfit/fit/least_squares.h — plus the CLI's default (`twistfit fit --a 5mm`: model
// auto). Every other method forces the viscoelastic model, so that rows differ in the solver only.
// Scenes (data from the exact evaluator, tests/analysis/synthetic.h, truth the seed's Fig. 3,
// a = 5 mm given): a ramp at 0.05 rad/s to 0.3 rad (x_max 4.8, into full slip) and a quarter
// period of 0.3 sin(2 pi t) (omega 1.9 -> 0 rad/s); i.i.d. noise 0.5, 2, 5 % of the plateau;
// 250, 1000 and 100,000 points (replicates R, R/2 and 1). The methods run on the same data
// (paired); lubkin and series only on the first 3 replicates and not at 100k points (lubkin
// costs 14 us per point and fails on most of the curve anyway).
// Per fit: CPU time of the fitting thread (CLOCK_THREAD_CPUTIME_ID: robust to other processes
// on a loaded machine, not to cache and frequency effects), status, relative error of mu, G, eta
// against the truth, whether each 95 % interval covers the truth, and the deviation from the
// reference fit of the same data (exact evaluator, analytic Jacobian, default solver) in units
// of the reference's standard error: the method's own numerical error, apart from the noise.
// Output: --csv FILE, one row per (method, scene, noise, points) cell; a markdown summary per
// method and point count on stdout. Reproducible: a replicate's data depend on (seed, cell, rep).
//
// Usage: twistfit_fit_methods [--replicates R] [--seed S] [--threads T] [--csv FILE]
//                             [--quick] [--detail TEXT] [--no-progress]
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "study_pool.h"
#include "synthetic.h"
#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/common/heap.h"

namespace {

namespace analysis = twistfit::analysis;
namespace fit = twistfit::fit;
namespace model = twistfit::model;
namespace ts = twistfit::testing;

struct Method {
  const char* name;
  model::Evaluator evaluator;
  fit::TrustRegion trust_region;
  fit::LinearSolver linear_solver;
  bool compress;
  fit::JacobianMethod jacobian;
  int starts;
  analysis::ModelChoice model_choice;
  bool limited;  // first 3 replicates only, not at 100k points
};

using TR = fit::TrustRegion;
using LS = fit::LinearSolver;
using JM = fit::JacobianMethod;
constexpr auto kVe = analysis::ModelChoice::kViscoelastic;
constexpr auto kFast = model::Evaluator::kFast;
constexpr auto kExact = model::Evaluator::kExact;
const Method kMethods[] = {
    {"fast, LM, QR, compressed (engine default)", kFast, TR::kLevenbergMarquardt, LS::kDenseQr, true, JM::kAnalytic, 1, kVe, false},
    {"twistfit fit default (model auto)", kFast, TR::kLevenbergMarquardt, LS::kDenseQr, true, JM::kAnalytic, 1, analysis::ModelChoice::kAuto, false},
    {"fast, LM, QR, all rows", kFast, TR::kLevenbergMarquardt, LS::kDenseQr, false, JM::kAnalytic, 1, kVe, false},
    {"fast, LM, normal Cholesky, all rows", kFast, TR::kLevenbergMarquardt, LS::kDenseNormalCholesky, false, JM::kAnalytic, 1, kVe, false},
    {"fast, dogleg, QR, compressed", kFast, TR::kDogleg, LS::kDenseQr, true, JM::kAnalytic, 1, kVe, false},
    {"fast, dogleg, QR, all rows", kFast, TR::kDogleg, LS::kDenseQr, false, JM::kAnalytic, 1, kVe, false},
    {"fast, numeric Jacobian", kFast, TR::kLevenbergMarquardt, LS::kDenseQr, true, JM::kNumeric, 1, kVe, false},
    {"fast, 8 starts", kFast, TR::kLevenbergMarquardt, LS::kDenseQr, true, JM::kAnalytic, 8, kVe, false},
    {"exact, LM, QR, compressed (reference)", kExact, TR::kLevenbergMarquardt, LS::kDenseQr, true, JM::kAnalytic, 1, kVe, false},
    {"exact, numeric Jacobian", kExact, TR::kLevenbergMarquardt, LS::kDenseQr, true, JM::kNumeric, 1, kVe, true},
    {"lubkin (seed Eqs. 10 + 12)", model::Evaluator::kLubkin, TR::kLevenbergMarquardt, LS::kDenseQr, true, JM::kAnalytic, 1, kVe, true},
    {"series (two-term, forced)", model::Evaluator::kSeries, TR::kLevenbergMarquardt, LS::kDenseQr, true, JM::kAnalytic, 1, kVe, true},
};
constexpr int kNumMethods = sizeof(kMethods) / sizeof(kMethods[0]);
constexpr int kReference = 8;

const char* const kScenes[] = {"ramp", "oscillation"};
const double kNoise[] = {0.005, 0.02, 0.05};  // sd / plateau
const int kPoints[] = {250, 1000, 100000};

struct Config {
  int replicates = 12;
  unsigned seed = 20261215;
  int threads = 0;
  std::string csv;
  std::string detail;  // --detail TEXT: every fit of the methods whose name contains TEXT, on stderr
  bool progress = true;
};

struct Cell {
  int scene, noise, points, reps;
};

struct One {  // one fit
  bool ran = false;
  double cpu_s = NAN;
  std::string status;
  double err[3] = {NAN, NAN, NAN};   // relative error of mu, G, eta
  bool covered[3] = {false, false, false};
  double dev_se = NAN;               // max over mu, G, eta of |theta - theta_ref| / se_ref
  std::string first_warning;
};

double ThreadCpu() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

analysis::TorsionTest Data(const Cell& c, unsigned seed) {
  const double sigma = kNoise[c.noise] * ts::Plateau();
  return c.scene == 0 ? ts::Ramp(ts::kTruth, 0.05, 0.3, c.points, sigma, seed)
                      : ts::QuarterPeriod(ts::kTruth, 0.3, 1.0, c.points, sigma, seed);
}

analysis::TorsionFitResult RunMethod(const Method& m, const analysis::TorsionTest& t, double* cpu_s) {
  analysis::TorsionFitOptions o;
  o.a.fixed = ts::kTruth.a;
  o.model = m.model_choice;
  if (m.model_choice != analysis::ModelChoice::kAuto) o.evaluator = m.evaluator;
  o.engine.trust_region = m.trust_region;
  o.engine.linear_solver = m.linear_solver;
  o.engine.compress_residuals = m.compress;
  o.engine.jacobian = m.jacobian;
  o.engine.num_starts = m.starts;
  const double t0 = ThreadCpu();
  analysis::TorsionFitResult r = analysis::FitTorsion({t}, o);
  *cpu_s = ThreadCpu() - t0;
  return r;
}

void Record(const analysis::TorsionFitResult& r, double cpu_s, One* out) {
  out->ran = true;
  out->cpu_s = cpu_s;
  out->status = analysis::ToString(r.status);
  if (!r.warnings.empty()) out->first_warning = r.warnings.front();
  const double truth[3] = {ts::kTruth.mu, ts::kTruth.G, ts::kTruth.eta};
  const char* names[3] = {"mu", "G", "eta"};
  for (int k = 0; k < 3; ++k) {
    try {
      const fit::ParameterResult& q = r.core.parameter(names[k]);
      out->err[k] = q.value / truth[k] - 1;
      out->covered[k] = q.ci && q.ci->lower <= truth[k] && truth[k] <= q.ci->upper;
    } catch (const std::exception&) {  // no such parameter (eta of an elastic fit): error 100 %
      out->err[k] = -1;
    }
  }
}

// Runs every method on replicate `rep` of cell `c`; out has kNumMethods entries.
void RunReplicate(const Config& cfg, const Cell& c, int cell_index, int rep, One* out) {
  const analysis::TorsionTest t = Data(c, cfg.seed + 1000003u * static_cast<unsigned>(cell_index) + static_cast<unsigned>(rep));
  std::vector<analysis::TorsionFitResult> res(kNumMethods);
  for (int m = 0; m < kNumMethods; ++m) {
    if (kMethods[m].limited && (rep >= 3 || c.points > 10000)) continue;
    double cpu = 0;
    try {
      res[m] = RunMethod(kMethods[m], t, &cpu);
      Record(res[m], cpu, &out[m]);
    } catch (const std::exception& e) {
      out[m].ran = true;
      out[m].status = std::string("error: ") + e.what();
    }
  }
  const fit::FitResult& ref = res[kReference].core;
  if (ref.parameters.empty()) return;
  for (int m = 0; m < kNumMethods; ++m) {
    if (!out[m].ran || res[m].core.parameters.empty()) continue;
    double worst = 0;
    for (const char* name : {"mu", "G", "eta"}) {
      try {
        const auto& q = ref.parameter(name);
        if (!q.standard_error || !(*q.standard_error > 0)) continue;
        worst = std::max(worst, std::abs(res[m].core.parameter(name).value - q.value) / *q.standard_error);
      } catch (const std::exception&) {
        worst = INFINITY;
      }
    }
    out[m].dev_se = worst;
  }
  if (cfg.detail.empty()) return;
  for (int m = 0; m < kNumMethods; ++m)
    if (out[m].ran && std::string(kMethods[m].name).find(cfg.detail) != std::string::npos)
      std::fprintf(stderr, "detail: %s | %s noise %g n %d rep %d | %s | err mu %.3g G %.3g eta %.3g | cover %d%d%d | dev %.3g se | %s\n",
                   kMethods[m].name, kScenes[c.scene], kNoise[c.noise], c.points, rep, out[m].status.c_str(), out[m].err[0],
                   out[m].err[1], out[m].err[2], out[m].covered[0], out[m].covered[1], out[m].covered[2], out[m].dev_se,
                   out[m].first_warning.c_str());
}

bool ParseArgs(int argc, char** argv, Config* c) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--replicates" && (v = next())) c->replicates = std::max(2, std::atoi(v));
    else if (a == "--seed" && (v = next())) c->seed = static_cast<unsigned>(std::strtoul(v, nullptr, 10));
    else if (a == "--threads" && (v = next())) c->threads = std::atoi(v);
    else if (a == "--csv" && (v = next())) c->csv = v;
    else if (a == "--detail" && (v = next())) c->detail = v;
    else if (a == "--quick") c->replicates = 4;
    else if (a == "--no-progress") c->progress = false;
    else return false;
  }
  return true;
}

struct Summary {  // over replicates (and, for the markdown, over cells)
  int fits = 0, ok = 0;
  std::vector<double> cpu, dev;
  double sq[3] = {0, 0, 0};
  int cov[3] = {0, 0, 0};
  void Add(const One& o) {
    if (!o.ran) return;
    ++fits;
    ok += o.status == "ok";
    cpu.push_back(o.cpu_s);
    dev.push_back(o.dev_se);
    for (int k = 0; k < 3; ++k) {
      sq[k] += std::isfinite(o.err[k]) ? o.err[k] * o.err[k] : 1.0;
      cov[k] += o.covered[k];
    }
  }
  double Rms(int k) const { return fits ? std::sqrt(sq[k] / fits) : NAN; }
  double RmsAll() const { return fits ? std::sqrt((sq[0] + sq[1] + sq[2]) / (3.0 * fits)) : NAN; }
  double Cov(int k) const { return fits ? 100.0 * cov[k] / fits : NAN; }
  double MaxDev() const {
    double w = 0;
    for (double d : dev) w = std::isnan(d) ? w : std::max(w, d);
    return w;
  }
};

void WriteCsv(const std::string& path, const std::vector<Cell>& cells, const std::vector<std::vector<std::vector<One>>>& all) {
  const std::string tmp = path + ".tmp";
  std::ofstream f(tmp);
  f << "method,scene,noise_frac,points,fits,ok_frac,cpu_ms_median,rms_err_mu,rms_err_G,rms_err_eta,rms_err_all,"
       "cover_mu,cover_G,cover_eta,dev_ref_se_median,dev_ref_se_max\n";
  for (int m = 0; m < kNumMethods; ++m)
    for (std::size_t ci = 0; ci < cells.size(); ++ci) {
      Summary s;
      for (const auto& rep : all[ci]) s.Add(rep[m]);
      if (s.fits == 0) continue;
      const Cell& c = cells[ci];
      char line[1024];
      std::snprintf(line, sizeof line, "\"%s\",%s,%g,%d,%d,%.4g,%.6g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g\n",
                    kMethods[m].name, kScenes[c.scene], kNoise[c.noise], c.points, s.fits, double(s.ok) / s.fits,
                    1e3 * twistfit::studies::Median(s.cpu), s.Rms(0), s.Rms(1), s.Rms(2), s.RmsAll(), s.Cov(0) / 100,
                    s.Cov(1) / 100, s.Cov(2) / 100, twistfit::studies::Median(s.dev), s.MaxDev());
      f << line;
    }
  f.close();
  std::rename(tmp.c_str(), path.c_str());
}

void PrintMarkdown(const Config& cfg, const std::vector<Cell>& cells, const std::vector<std::vector<std::vector<One>>>& all,
                   double elapsed, int threads) {
  std::printf("## Whole fits: time against accuracy per method\n\n");
  std::printf("`twistfit_fit_methods --replicates %d --seed %u` (scripts/fit_speed_accuracy.sh), %.0f s on %d threads. "
              "Ramp and quarter oscillation x noise 0.5 / 2 / 5 %% of the plateau, pooled; truth seed Fig. 3, a given. "
              "Time: median CPU time of the fitting thread per fit. Error: RMS relative error against the truth. "
              "Coverage: of the 95 %% intervals. Dev: worst |theta - theta_ref| / se_ref against the exact-evaluator fit of "
              "the same data (the method's own numerical error).\n\n",
              cfg.replicates, cfg.seed, elapsed, threads);
  std::printf("| method | points | fits | ok %% | ms/fit | RMS err mu / G / eta %% | coverage mu / G / eta %% | dev median / max [se] |\n");
  std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
  for (int points : kPoints)
    for (int m = 0; m < kNumMethods; ++m) {
      Summary s;
      for (std::size_t ci = 0; ci < cells.size(); ++ci)
        if (cells[ci].points == points)
          for (const auto& rep : all[ci]) s.Add(rep[m]);
      if (s.fits == 0) continue;
      std::printf("| %s | %d | %d | %.0f | %.3g | %.2g / %.2g / %.2g | %.0f / %.0f / %.0f | %.2g / %.2g |\n", kMethods[m].name,
                  points, s.fits, 100.0 * s.ok / s.fits, 1e3 * twistfit::studies::Median(s.cpu), 100 * s.Rms(0),
                  100 * s.Rms(1), 100 * s.Rms(2), s.Cov(0), s.Cov(1), s.Cov(2), twistfit::studies::Median(s.dev), s.MaxDev());
    }
}

}  // namespace

int main(int argc, char** argv) {
  twistfit::KeepFreedMemory();  // many fits in a row, as twistfit runs (twistfit/common/heap.h)
  twistfit::fit::QuietSolverLog();
  Config cfg;
  if (!ParseArgs(argc, argv, &cfg)) {
    std::fprintf(stderr, "usage: twistfit_fit_methods [--replicates R] [--seed S] [--threads T] [--csv FILE] [--quick] [--detail TEXT] [--no-progress]\n");
    return 2;
  }
  std::vector<Cell> cells;
  for (int points : {100000, 1000, 250})  // the heavy cells first: the pool balances better
    for (int s = 0; s < 2; ++s)
      for (int nz = 0; nz < 3; ++nz)
        cells.push_back({s, nz, points, points > 10000 ? 1 : points > 500 ? std::max(2, cfg.replicates / 2) : cfg.replicates});
  struct Item {
    int cell, rep;
  };
  std::vector<Item> items;
  for (int ci = 0; ci < static_cast<int>(cells.size()); ++ci)
    for (int r = 0; r < cells[ci].reps; ++r) items.push_back({ci, r});
  std::vector<std::vector<std::vector<One>>> all(cells.size());
  for (std::size_t ci = 0; ci < cells.size(); ++ci)
    all[ci].assign(static_cast<std::size_t>(cells[ci].reps), std::vector<One>(kNumMethods));
  int threads = 0;
  const double elapsed = twistfit::studies::RunPool(
      static_cast<int>(items.size()), cfg.threads, cfg.progress, "fit methods", "replicates",
      [&](int i) {
        const Item& it = items[i];
        RunReplicate(cfg, cells[it.cell], it.cell, it.rep, all[it.cell][it.rep].data());
      },
      &threads);
  if (!cfg.csv.empty()) WriteCsv(cfg.csv, cells, all);
  PrintMarkdown(cfg, cells, all, elapsed, threads);
  return 0;
}
