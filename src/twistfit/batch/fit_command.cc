// The batch's `fit` command: read the export, build the tests (analysis/from_dataset.h), fit
// (analysis::FitTorsion) and keep the JSON report (analysis::ToJson) with the summary fields
// taken from it, so that the summary follows the report's contract (../shared/docs/cli.md, fit) and
// whatever statuses the fit gives.
//
// The option mapping is the batch's own thin copy of the fit command's (apps/twistfit/cmd_fit.cc):
// the same names, syntax and units; a manifest cell holds what the flag would.
#include <chrono>
#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

#include "twistfit/analysis/hertz_option.h"
#include "twistfit/analysis/parameters.h"
#include "twistfit/analysis/from_dataset.h"
#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/batch/command.h"
#include "twistfit/batch/command_util.h"
#include "twistfit/common/error.h"
#include "twistfit/common/names.h"
#include "twistfit/common/units.h"

namespace twistfit::batch {
namespace {

using Json = nlohmann::ordered_json;
using detail::Clock;
using detail::EstimateOf;
using detail::Number;
using detail::Positive;
using detail::Range;

struct FitJob {
  std::string step;
  std::optional<double> P;
  analysis::TorsionFitOptions fit;
};

// Splits "x;y;z" (the cell form of a repeatable flag) into its items.
std::vector<std::string> Items(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto semi = text.find(';', start);
    const std::string item = text.substr(start, semi == std::string::npos ? std::string::npos : semi - start);
    if (!item.empty()) out.push_back(item);
    if (semi == std::string::npos) break;
    start = semi + 1;
  }
  return out;
}

// "KEY=VALUE" -> (KEY, VALUE), UsageError naming the option otherwise.
std::pair<std::string, std::string> KeyValue(const std::string& item, const std::string& option) {
  const auto eq = item.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError("--" + option + ": expected NAME=VALUE, found \"" + item + "\"");
  return {item.substr(0, eq), item.substr(eq + 1)};
}

void ApplyParameterItems(analysis::TorsionFitOptions& o, const std::string& option, const std::string& text) {
  for (const auto& item : Items(text)) {
    const auto [k, v] = KeyValue(item, option);
    analysis::ParameterSetting& s = analysis::ParameterSettingOf(o, k);
    if (option == "fix") s.fixed = ParseQuantity(v, analysis::ParameterDimension(k), "fix " + k);
    else if (option == "start") s.start = ParseQuantity(v, analysis::ParameterDimension(k), "start " + k);
    else std::tie(s.lower, s.upper) = Range(v, analysis::ParameterDimension(k), "bounds " + k);
  }
}

void ApplyOne(FitJob& j, const std::string& k, const std::string& v) {
  analysis::TorsionFitOptions& o = j.fit;
  if (k == "step") j.step = v;
  else if (k == "P") j.P = Positive(v, Dimension::kForce, "P");
  else if (k == "a") o.a.fixed = Positive(v, Dimension::kLength, "a");
  else if (k == "a_sd") o.a_prior_sd = Positive(v, Dimension::kLength, "a-sd");
  else if (k == "a_bounds") std::tie(o.a_min, o.a_max) = Range(v, Dimension::kLength, "a-bounds");
  else if (k == "hertz") o.hertz = analysis::FitHertzTie(analysis::ParseHertzOption(v));
  else if (k == "model") o.model = ParseName<analysis::ModelChoice>(analysis::kModelChoices, v, "model");
  else if (k == "ci") o.engine.interval_method = ParseName<fit::IntervalMethod>(fit::kIntervalMethods, v, "ci");
  else if (k == "level") {
    o.engine.confidence_level = detail::Level(v);
  } else if (k == "evaluator") {
    o.evaluator = ParseName<model::Evaluator>(model::kEvaluators, v, "evaluator");
  } else if (k == "starts" || k == "seed") {
    char* end = nullptr;
    const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
    if (end == v.c_str() || *end != '\0' || (k == "starts" && (n < 1 || n > 1000)))
      throw UsageError("--" + k + ": expected a whole number" + (k == "starts" ? " from 1 to 1000" : "") + ", found \"" + v + "\"");
    if (k == "starts") o.engine.num_starts = static_cast<int>(n);
    else o.engine.seed = n;
  } else if (k == "fix" || k == "start" || k == "bounds") {
    ApplyParameterItems(o, k, v);
  } else {
    detail::NotAnOption(FitCommand(), k);
  }
}

FitJob Parse(const OptionSet& options) {
  FitJob j;
  for (const auto& [k, v] : options) ApplyOne(j, k, v);
  // --a with --a-sd is a prior on a (its mean), as in `fit`.
  if (j.fit.a_prior_sd) {
    if (!j.fit.a.fixed) throw UsageError("--a-sd needs --a (the measured contact radius)");
    j.fit.a_prior_mean = j.fit.a.fixed;
    j.fit.a.fixed.reset();
  }
  return j;
}

void SummaryFromReport(const Json& report, SampleResult& r) {
  const Json& params = report.contains("parameters") ? report["parameters"] : Json::object();
  const Json& derived = report.contains("derived") ? report["derived"] : Json::object();
  for (std::size_t k = 0; k < kQuantities.size(); ++k) {
    const char* name = kQuantities[k];
    if (params.contains(name)) r.estimates[k] = EstimateOf(params[name], "stderr");
    else if (derived.contains(name)) r.estimates[k] = EstimateOf(derived[name], "stderr");
  }
  r.sse = Number(report, "sse");
  if (report.contains("n") && report["n"].is_number_integer()) r.n = report["n"].get<std::int64_t>();
  if (report.contains("model") && report["model"].contains("name")) r.model = report["model"]["name"].get<std::string>();
  r.message = detail::JoinedWarnings(report);
}

class Fit final : public SampleCommand {
 public:
  std::string_view name() const override { return "fit"; }
  const std::vector<OptionSpec>& options() const override {
    static const std::vector<OptionSpec> specs = {
        {"step", "Step to fit: number or exact name (default: every step with angle and torque)"},
        {"P", "Normal force, overriding the file's channel (e.g. 20N)"},
        {"a", "Measured contact radius (fixed, or the mean of a prior with a_sd)"},
        {"a_sd", "Standard uncertainty of a (Gaussian prior)"},
        {"a_bounds", "Range of a, LO:HI (e.g. 4mm:7mm)"},
        {"hertz", "Tie a to the load by Hertz: R=RADIUS,Estar=MODULUS (or R=..,nu=..)"},
        {"model", JoinNames<analysis::ModelChoice>(analysis::kModelChoices, "|")},
        {"ci", "Interval method: " + JoinNames<fit::IntervalMethod>(fit::kIntervalMethods, "|")},
        {"level", "Confidence level (default 0.95)"},
        {"evaluator", "Force the master-curve evaluator: " + JoinNames<model::Evaluator>(model::kEvaluators, "|")},
        {"starts", "Number of solver starts (multi-start)"},
        {"seed", "Seed of multi-start and bootstrap"},
        {"fix", "Hold a parameter: NAME=VALUE", true},
        {"bounds", "Bounds of a parameter: NAME=LO:HI", true},
        {"start", "Start value: NAME=VALUE", true}};
    return specs;
  }
  void Check(const OptionSet& options) const override { Parse(options); }
  SampleResult Run(std::string_view bytes, const std::string& path, const OptionSet& options) const override;
};

// The batch's "usable" is the fit's ok (result.h).
static_assert(NameOf<analysis::TorsionStatus>(analysis::kTorsionStatuses, analysis::TorsionStatus::kOk) == kStatusOk);

SampleResult Fit::Run(std::string_view bytes, const std::string& path, const OptionSet& options) const {
  SampleResult r;
  const FitJob job = Parse(options);
  const auto tests = detail::ReadSampleTests(bytes, path, job.step, job.P, r);
  if (!tests) return r;
  detail::Guarded(r, Clock::now(), [&](SampleResult& out) {
    const analysis::TorsionFitResult fit = analysis::FitTorsion(*tests, job.fit);
    if (fit.status == analysis::TorsionStatus::kInvalid) {  // what `fit` reports as bad usage (exit 2)
      out.status = "invalid_input", out.message = fit.core.message;
      return;
    }
    const Json report = analysis::ToJson(fit, {path});
    out.status = analysis::ToString(fit.status);
    SummaryFromReport(report, out);
    out.report = report.dump();
    out.curve = Decimate(fit.fitted_beta, fit.fitted_torque, fit.fitted);
  });
  return r;
}

}  // namespace

const SampleCommand& FitCommand() {
  static const Fit fit;
  return fit;
}

}  // namespace twistfit::batch
