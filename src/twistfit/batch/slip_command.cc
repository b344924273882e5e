// The batch's `slip` command: read the export, build the tests (analysis/from_dataset.h), find the
// full-slip window and mu (analysis::SlipAnalysis) and keep its JSON report (analysis::ToJson,
// "twistfit.slip/1"), with the summary fields taken from it:
//   mu            <- "mu" (one test: its mu; several tests or steps: the mean of the repeats),
//   a             <- "a_m" (one test),
//   torque_max_Nm <- "torque_slip_Nm" (the measured sliding torque M_max = 3 pi mu P a/16),
//   n             <- the window's points (one test) or the repeats averaged,
// each with its standard uncertainty ("sd") as the stderr the group statistics weight by, and
// the interval at the level. Status and message are the analysis's ("ok", "no_full_slip" with
// the reason); bad input is "invalid_input" (no torque, no normal force and no P, a window with
// fewer than 5 points). The curve kept for the group plot is the loading branch (twist and
// torque with the offset removed, mirrored to positive) with the sliding torque over the window
// as its "fitted" column (NaN outside it), one repeat after the other.
//
// The options have the names, syntax and units of `twistfit slip` (apps/twistfit/cmd_slip.cc).
#include <cmath>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include "twistfit/analysis/hertz_option.h"
#include "twistfit/analysis/slip.h"
#include "twistfit/batch/command.h"
#include "twistfit/batch/command_util.h"
#include "twistfit/common/error.h"
#include "twistfit/common/units.h"

namespace twistfit::batch {
namespace {

using Json = nlohmann::ordered_json;
using detail::Clock;
using detail::Seconds;

struct SlipJob {
  std::string step;
  std::optional<double> P;
  analysis::SlipOptions slip;
};

SlipJob Parse(const OptionSet& options) {
  SlipJob j;
  analysis::SlipOptions& o = j.slip;
  for (const auto& [k, v] : options) {
    if (k == "step") j.step = v;
    else if (k == "P") j.P = detail::Positive(v, Dimension::kForce, "P");
    else if (k == "a") o.a = detail::Positive(v, Dimension::kLength, "a");
    else if (k == "a_sd") o.a_sd = detail::Positive(v, Dimension::kLength, "a-sd");
    else if (k == "hertz") o.hertz = analysis::SlipHertzOf(analysis::ParseHertzOption(v));
    else if (k == "window") {
      if (v != "auto") std::tie(o.window_lo, o.window_hi) = detail::Range(v, Dimension::kAngle, "window");
    } else if (k == "torque_offset") o.torque_offset = ParseQuantity(v, Dimension::kTorque, "torque-offset");
    else if (k == "level") o.level = detail::Level(v);
    else detail::NotAnOption(SlipCommand(), k);
  }
  o.P_from_option = j.P.has_value();
  if (o.a_sd && !o.a) throw UsageError("--a-sd needs --a (the measured contact radius)");
  if (o.a && o.hertz) throw UsageError("give the contact radius either by --a or by --hertz, not both");
  if (!o.a && !o.hertz)
    throw UsageError("batch --command slip needs the contact radius: --a 5mm [--a-sd 0.2mm] or --hertz R=35mm,Estar=5MPa[,plate] "
                     "(on the command line or as a manifest column)");
  return j;
}

void SummaryFromReport(const Json& j, SampleResult& r) {
  const auto put = [&](const char* quantity, const char* key) {
    for (std::size_t k = 0; k < kQuantities.size(); ++k)
      if (std::string_view(kQuantities[k]) == quantity && j.contains(key)) r.estimates[k] = detail::EstimateOf(j[key], "sd");
  };
  put("mu", "mu");
  put("a", "a_m");
  put("torque_max_Nm", "torque_slip_Nm");
  if (j.contains("window") && j["window"].contains("points")) r.n = j["window"]["points"].get<std::int64_t>();
  else if (j.contains("mu") && j["mu"].contains("n")) r.n = j["mu"]["n"].get<std::int64_t>();
  r.model = "slip";
  r.message = detail::JoinedWarnings(j);
}

// The loading branches with the sliding torque over each window (see the header).
Curve SlipCurve(const analysis::SlipResult& s, const std::vector<analysis::TorsionTest>& tests) {
  std::vector<double> beta, torque, fitted;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < s.repeats.size() && k < tests.size(); ++k) {
    const analysis::SlipRepeat& rep = s.repeats[k];
    const analysis::TorsionTest& t = tests[k];
    for (std::size_t i = rep.branch_first; i <= rep.branch_last && i < t.beta_rad.size(); ++i) {
      if (!std::isfinite(t.beta_rad[i]) || !std::isfinite(t.torque_Nm[i])) continue;
      const bool in = rep.window && i >= rep.window->first && i <= rep.window->last;
      beta.push_back(rep.sign * t.beta_rad[i]);
      torque.push_back(rep.sign * (t.torque_Nm[i] - rep.torque_offset.value));
      fitted.push_back(in ? rep.torque_slip.value : nan);
    }
  }
  return Decimate(beta, torque, fitted);
}

class Slip final : public SampleCommand {
 public:
  std::string_view name() const override { return "slip"; }
  const std::vector<OptionSpec>& options() const override {
    static const std::vector<OptionSpec> specs = {
        {"step", "Step to use: number or exact name (default: every step with angle and torque; each a repeat)"},
        {"P", "Normal force, overriding the file's channel (e.g. 20N)"},
        {"a", "Measured contact radius (e.g. 5mm)"},
        {"a_sd", "Standard uncertainty of a"},
        {"hertz", "a from Hertz: R=FRUIT_RADIUS,Estar=MODULUS[,plate][,R_sd=..][,Estar_sd=..] (R: each fruit's radius)"},
        {"window", "slip: the full-slip window, auto or LO:HI in twist (e.g. 8deg:16deg)"},
        {"torque_offset", "slip: the torque zero offset (default: estimated from the unloaded or resting start)"},
        {"level", "Confidence level (default 0.95)"}};
    return specs;
  }
  void Check(const OptionSet& options) const override { Parse(options); }
  SampleResult Run(std::string_view bytes, const std::string& path, const OptionSet& options) const override;
};

SampleResult Slip::Run(std::string_view bytes, const std::string& path, const OptionSet& options) const {
  SampleResult r;
  const SlipJob job = Parse(options);
  const auto tests = detail::ReadSampleTests(bytes, path, job.step, job.P, r);
  if (!tests) return r;
  const auto t1 = Clock::now();
  try {
    const analysis::SlipResult s = analysis::SlipAnalysis(*tests, job.slip);
    const Json report = analysis::ToJson(s, {path});
    r.status = s.status;
    SummaryFromReport(report, r);
    r.report = report.dump();
    r.curve = SlipCurve(s, *tests);
  } catch (const UsageError& e) {  // options that contradict the data
    r.status = "invalid_input", r.message = e.what();
  } catch (const InputError& e) {  // no torque, no normal force, a window with < 5 points
    r.status = "invalid_input", r.message = e.what();
  } catch (const std::exception& e) {
    r.status = "error", r.message = e.what();
  }
  r.work_s = Seconds(t1, Clock::now());
  return r;
}

}  // namespace

const SampleCommand& SlipCommand() {
  static const Slip slip;
  return slip;
}

}  // namespace twistfit::batch
