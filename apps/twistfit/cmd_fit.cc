// twistfit fit — contact parameters of one test (or several, jointly) (../shared/docs/cli.md, "fit").
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "fit_plot.h"
#include "fit_report.h"
#include "read_options.h"
#include "twistfit/analysis/hertz_option.h"
#include "twistfit/analysis/parameters.h"
#include "twistfit/analysis/from_dataset.h"
#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/analysis/torsion_report.h"
#include "twistfit/common/error.h"
#include "twistfit/common/names.h"
#include "twistfit/common/format.h"
#include "twistfit/io/reader.h"

namespace twistfit::cli {
namespace {

struct FitCliOptions {
  std::vector<std::string> files;
  std::string step;
  QuantityOption P{"", Dimension::kForce, "P"};
  QuantityOption a{"", Dimension::kLength, "a"};
  QuantityOption a_sd{"", Dimension::kLength, "a-sd"};
  std::string a_bounds, hertz;
  std::vector<std::string> fix, bounds, start;
  std::string model = "auto", ci = "wald", evaluator, json, plot, shared;
  std::string branch = "auto", window, torque_offset = "auto";
  int starts = 1;
  int bootstrap = 0;  // replicates; 0 = the engine's default
  bool ci_given = false;
  unsigned long long seed = 20240601;
  double level = 0.95;
  io::ReadOptions read;
  std::string delimiter, decimal;
};

// "NAME=VALUE" -> (NAME, VALUE), both as text (the caller parses VALUE with its unit)
std::pair<std::string, std::string> SplitAssign(const std::string& text, const char* option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError(std::string("--") + option + ": expected NAME=VALUE, found \"" + text + "\"");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::pair<double, double> ParseRange(const std::string& text, Dimension d, const std::string& option) {
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    throw UsageError("--" + option + ": expected LO:HI, found \"" + text + "\"");
  const double lo = ParseQuantity(text.substr(0, colon), d, option);
  const double hi = ParseQuantity(text.substr(colon + 1), d, option);
  if (!(lo < hi)) throw UsageError("--" + option + ": LO must be below HI, found \"" + text + "\"");
  return {lo, hi};
}

// --window LO:HI: a time range (s, min, ...) or a twist range (rad, deg, mrad): the unit says
// which; bare numbers are seconds.
analysis::Window ParseWindow(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw UsageError("--window: expected LO:HI (e.g. 2s:30s or 0rad:0.3rad), found \"" + text + "\"");
  analysis::Window w;
  try {
    const auto [lo, hi] = ParseRange(text, Dimension::kTime, "window");
    w.by_time = true, w.lo = lo, w.hi = hi;
  } catch (const UsageError&) {
    try {
      const auto [lo, hi] = ParseRange(text, Dimension::kAngle, "window");
      w.by_time = false, w.lo = lo, w.hi = hi;
    } catch (const UsageError&) {
      throw UsageError("--window: expected a time range (2s:30s) or a twist range (0rad:0.3rad, 0deg:15deg) with LO below HI, found \"" +
                       text + "\"");
    }
  }
  return w;
}

analysis::TorsionFitOptions BuildOptions(const FitCliOptions& c) {
  analysis::TorsionFitOptions o;
  o.model = ParseName<analysis::ModelChoice>(analysis::kModelChoices, c.model, "model");
  const auto ci = ParseName<fit::IntervalMethod>(fit::kIntervalMethods, c.ci, "ci");
  o.engine.interval_method = ci;
  o.intervals_auto = !c.ci_given && c.bootstrap == 0;  // the Wald check may switch to profile
  if (c.bootstrap != 0) {  // --bootstrap N: the replicate count, and bootstrap intervals
    if (c.bootstrap < 20) throw UsageError("--bootstrap: expected at least 20 replicates, found " + std::to_string(c.bootstrap));
    if (c.ci_given && ci != fit::IntervalMethod::kBootstrap)
      throw UsageError("--bootstrap " + std::to_string(c.bootstrap) + " asks for bootstrap intervals, but --ci " + c.ci +
                       " for " + c.ci + " intervals: give one of the two (or --ci bootstrap)");
    o.engine.interval_method = fit::IntervalMethod::kBootstrap;
    o.engine.bootstrap_samples = c.bootstrap;
  }
  if (!c.evaluator.empty()) {
    o.evaluator = ParseName<model::Evaluator>(model::kEvaluators, c.evaluator, "evaluator");
  }
  if (c.starts < 1) throw UsageError("--starts: must be at least 1");
  o.engine.num_starts = c.starts;
  o.engine.seed = c.seed;
  if (!(c.level > 0 && c.level < 1)) throw UsageError("--level: must be in (0, 1)");
  o.engine.confidence_level = c.level;
  if (c.a.given()) {
    if (c.a_sd.given()) {
      o.a_prior_mean = c.a.si();
      o.a_prior_sd = c.a_sd.si();
      if (!(*o.a_prior_sd > 0)) throw UsageError("--a-sd: must be positive");
    } else {
      o.a.fixed = c.a.si();
    }
    if (!(c.a.si() > 0)) throw UsageError("--a: must be positive");
  } else if (c.a_sd.given()) {
    throw UsageError("--a-sd needs --a (the measured contact radius)");
  }
  if (!c.a_bounds.empty()) {
    const auto [lo, hi] = ParseRange(c.a_bounds, Dimension::kLength, "a-bounds");
    o.a_min = lo, o.a_max = hi;
  }
  if (!c.hertz.empty()) o.hertz = analysis::FitHertzTie(analysis::ParseHertzOption(c.hertz));
  // Contradictory options are not resolved silently (issue 9): each names both.
  if (c.a.given() && !c.a_bounds.empty())
    throw UsageError("--a " + c.a.text + " gives the contact radius, --a-bounds " + c.a_bounds +
                     " a range for it: give one of the two (--a with --a-sd for an uncertain radius)");
  for (const auto& f : c.fix) {
    const auto [k, v] = SplitAssign(f, "fix");
    if (k == "a" && c.a.given())
      throw UsageError("--a " + c.a.text + " and --fix " + f + " both set a: give one of the two");
    if (k == "eta" && c.model == "elastic")
      throw UsageError("--model elastic has no eta, but --fix " + f + " sets it: drop one of the two (--model viscoelastic --fix " +
                       f + " holds eta there)");
    analysis::ParameterSettingOf(o, k).fixed = ParseQuantity(v, analysis::ParameterDimension(k), "fix " + k);
  }
  for (const auto& s : c.start) {
    const auto [k, v] = SplitAssign(s, "start");
    analysis::ParameterSettingOf(o, k).start = ParseQuantity(v, analysis::ParameterDimension(k), "start " + k);
  }
  for (const auto& b : c.bounds) {
    const auto [k, v] = SplitAssign(b, "bounds");
    const auto [lo, hi] = ParseRange(v, analysis::ParameterDimension(k), "bounds " + k);
    analysis::ParameterSettingOf(o, k).lower = lo;
    analysis::ParameterSettingOf(o, k).upper = hi;
  }
  o.branch = ParseName<analysis::BranchMode>(analysis::kBranchModes, c.branch, "branch");
  if (!c.window.empty()) o.window = ParseWindow(c.window);
  if (c.torque_offset == "none") {
    o.torque_offset = analysis::TorsionFitOptions::Offset::kNone;
  } else if (c.torque_offset != "auto") {
    o.torque_offset = analysis::TorsionFitOptions::Offset::kFixed;
    o.torque_offset_value = ParseQuantity(c.torque_offset, Dimension::kTorque, "torque-offset");
  }
  if (!c.shared.empty()) {
    // --shared mu,G,eta: every other parameter is estimated per file.
    std::vector<std::string> shared;
    for (const std::string_view item : SplitList(c.shared)) {  // an empty item is a bad name, as any other
      shared.emplace_back(item);
      analysis::ParameterDimension(shared.back());
    }
    for (const analysis::ParameterInfo& p : analysis::kParameters)
      if (std::find(shared.begin(), shared.end(), p.name) == shared.end()) o.per_test.emplace_back(p.name);
  }
  return o;
}

int RunFit(const FitCliOptions& c) {
  CheckOutputPaths({{"--json", c.json}, {"--plot", c.plot, false, "gnuplot"}});
  for (std::size_t i = 0; i < c.files.size(); ++i)
    for (std::size_t k = 0; k < i; ++k) {
      std::error_code e1, e2;
      const bool same = c.files[i] == c.files[k] || std::filesystem::equivalent(c.files[i], c.files[k], e1);
      (void)e2;
      if (same)
        throw UsageError("file " + std::to_string(k + 1) + " (" + c.files[k] + ") and file " + std::to_string(i + 1) + " (" +
                         c.files[i] + ") are the same file: a joint fit of a test with itself would double n and narrow the intervals");
    }
  if (c.a_bounds.empty())
    CheckBareNumber("--a", c.a.text, Dimension::kLength, analysis::DefaultBounds("a").lower, analysis::DefaultBounds("a").upper);
  const analysis::TorsionFitOptions o = BuildOptions(c);
  const std::vector<analysis::TorsionTest> tests = ReadTests(c.files, c.read, c.delimiter, c.decimal, c.step, c.P);
  if (isatty(STDERR_FILENO)) std::fprintf(stderr, "twistfit fit: fitting %zu test(s)...\n", tests.size());
  const analysis::TorsionFitResult r = analysis::FitTorsion(tests, o);
  if (r.status == analysis::TorsionStatus::kInvalid) throw UsageError(r.core.message);
  const std::string json = analysis::ReportJson(r, c.files, tests, o, TWISTFIT_VERSION).dump(2) + "\n";
  const std::string table = FitReportTable(r, tests, o);
  WriteTableAndJson(table, json, c.json);
  if (!c.plot.empty()) WriteFitPlot(c.plot, r, tests);
  return r.usable() ? 0 : 1;
}

}  // namespace

void SetupFit(CLI::App* sub, int* exit_code) {
  auto opt = std::make_shared<FitCliOptions>();
  sub->add_option("files", opt->files, "Rheometer exports (several: a joint fit; - for standard input)")->required();
  sub->add_option("--step", opt->step, "Step to fit: number or exact name (default: every step with angle and torque)");
  sub->add_option("--P", opt->P.text, "Normal force, overriding the file's channel (e.g. 20N)");
  sub->add_option("--a", opt->a.text, "Measured contact radius (fixed, or the mean of a prior with --a-sd)");
  sub->add_option("--a-sd", opt->a_sd.text, "Standard uncertainty of --a (Gaussian prior)");
  sub->add_option("--a-bounds", opt->a_bounds, "Range of a, LO:HI (e.g. 4mm:7mm)");
  sub->add_option("--hertz", opt->hertz,
                  "Tie a to the load by Hertz: R=FRUIT_RADIUS,Estar=MODULUS[,plate] (R: each fruit's radius; or nu=.. for E* from G: mu and G then stay confounded)");
  sub->add_option("--fix", opt->fix, "Hold a parameter: NAME=VALUE (repeatable)");
  sub->add_option("--bounds", opt->bounds, "Bounds of a parameter: NAME=LO:HI (repeatable)");
  sub->add_option("--start", opt->start, "Start value: NAME=VALUE (default: from the data)");
  sub->add_option("--model", opt->model, JoinNames<analysis::ModelChoice>(analysis::kModelChoices, "|"))->capture_default_str();
  sub->add_option("--ci", opt->ci, "Interval method: " + JoinNames<fit::IntervalMethod>(fit::kIntervalMethods, "|"))
      ->capture_default_str();
  sub->add_option("--level", opt->level, "Confidence level")->capture_default_str();
  sub->add_option("--evaluator", opt->evaluator,
                  "Force the master-curve evaluator: " + JoinNames<model::Evaluator>(model::kEvaluators, "|"));
  sub->add_option("--starts", opt->starts, "Number of solver starts (multi-start)")->capture_default_str();
  sub->add_option("--bootstrap", opt->bootstrap, "Bootstrap intervals from N replicates (implies --ci bootstrap; default 400)");
  sub->add_option("--seed", opt->seed, "Seed of multi-start and bootstrap")->capture_default_str();
  sub->add_option("--branch", opt->branch,
                  "auto (the whole twist history, Masing at its turning points) | loading (the first run, from rest) | "
                  "unloading (the first run, starting at a turning point)")
      ->capture_default_str();
  sub->add_option("--torque-offset", opt->torque_offset,
                  "Torque zero offset: auto (fitted where rest points, a static test or a turning point determine it; else 0 and a warning) | none (the torque was zeroed) | a value (0.1mN.m)")
      ->capture_default_str();
  sub->add_option("--window", opt->window, "Fit only the points in a time (2s:30s) or twist (0rad:0.3rad) range");
  sub->add_option("--shared", opt->shared, "Joint fit: parameters shared by all files (the rest per file)");
  sub->add_option("--json", opt->json, "Write the JSON report here ('-' = stdout)");
  sub->add_option("--plot", opt->plot, "Draw data, fit and residuals to this SVG (gnuplot)");
  AddReadOptions(sub, &opt->read, &opt->delimiter, &opt->decimal);
  sub->callback([opt, exit_code, sub] {
    opt->ci_given = sub->count("--ci") > 0;
    *exit_code = RunFit(*opt);
  });
}

}  // namespace twistfit::cli
