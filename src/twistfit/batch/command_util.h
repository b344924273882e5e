// twistfit/batch/command_util.h — what the batch's per-sample commands (fit_command.cc,
// slip_command.cc) share: option text to values, the reading of a sample into tests, timing.
// Internal to the batch library.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "twistfit/analysis/from_dataset.h"
#include "twistfit/batch/command.h"
#include "twistfit/common/units.h"

namespace twistfit::batch::detail {

using Clock = std::chrono::steady_clock;
inline double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// ParseQuantity, then > 0; UsageError "--OPTION: must be positive, found ..." otherwise.
double Positive(const std::string& text, Dimension d, const std::string& option);
// "LO:HI" with LO < HI, both in dimension d.
std::pair<double, double> Range(const std::string& text, Dimension d, const std::string& option);
// A confidence level in (0, 1).
double Level(const std::string& text);
// UsageError: `name` is not an option of `command` (listing its options).
[[noreturn]] void NotAnOption(const SampleCommand& command, const std::string& name);

// The tests of one sample: the bytes read as an export (path names it in messages) with `step`,
// and P replacing the normal force when given. On failure returns nullopt with r.status
// "unreadable" (the reader refused the bytes) or "invalid_input" (no test in them) and the
// reason in r.message. r.read_s is set either way.
std::optional<std::vector<analysis::TorsionTest>> ReadSampleTests(std::string_view bytes, const std::string& path,
                                                                  const std::string& step, std::optional<double> P,
                                                                  SampleResult& r);

// A report's number at `key`, if it is one.
std::optional<double> Number(const nlohmann::ordered_json& j, const char* key);
// value, interval (the "ciNN" key of any level) and standard error (`se_key`) of a report entry.
Estimate EstimateOf(const nlohmann::ordered_json& q, const char* se_key);
// The report's "warnings" joined by "; ".
std::string JoinedWarnings(const nlohmann::ordered_json& report);

}  // namespace twistfit::batch::detail
