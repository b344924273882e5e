// Shared pieces of the batch commands (command_util.h).
#include "twistfit/batch/command_util.h"

#include <cctype>

#include "twistfit/common/error.h"
#include "twistfit/io/reader.h"

namespace twistfit::batch::detail {

double Positive(const std::string& text, Dimension d, const std::string& option) {
  const double v = ParseQuantity(text, d, option);
  if (!(v > 0)) throw UsageError("--" + option + ": must be positive, found \"" + text + "\"");
  return v;
}

std::pair<double, double> Range(const std::string& text, Dimension d, const std::string& option) {
  const auto colon = text.find(':', 1);
  if (colon == std::string::npos) throw UsageError("--" + option + ": expected LO:HI, found \"" + text + "\"");
  const double lo = ParseQuantity(text.substr(0, colon), d, option);
  const double hi = ParseQuantity(text.substr(colon + 1), d, option);
  if (!(lo < hi)) throw UsageError("--" + option + ": LO must be below HI, found \"" + text + "\"");
  return {lo, hi};
}

double Level(const std::string& text) {
  const double l = ParseQuantity(text, Dimension::kDimensionless, "level");
  if (!(l > 0 && l < 1)) throw UsageError("--level: must be in (0, 1), found \"" + text + "\"");
  return l;
}

void NotAnOption(const SampleCommand& command, const std::string& name) {
  std::string list;
  for (const OptionSpec& o : command.options()) list += (list.empty() ? "" : ", ") + o.name;
  std::string flag = "--" + name;
  for (char& c : flag) c = c == '_' ? '-' : c;
  throw UsageError(flag + " (" + name + ") is not an option of `batch --command " + std::string(command.name()) +
                   "` (its options: " + list + ")");
}

std::optional<std::vector<analysis::TorsionTest>> ReadSampleTests(std::string_view bytes, const std::string& path,
                                                                  const std::string& step, std::optional<double> P,
                                                                  SampleResult& r) {
  const auto t0 = Clock::now();
  std::optional<std::vector<analysis::TorsionTest>> tests;
  try {
    io::ReadOptions ro;
    ro.step = step;
    io::Dataset ds = io::ReadBuffer(bytes, path, ro);
    try {
      tests = analysis::TestsFromDataset(std::move(ds), step, P);
    } catch (const std::exception& e) {
      r.status = "invalid_input", r.message = e.what();
    }
  } catch (const std::exception& e) {
    r.status = "unreadable", r.message = e.what();
  }
  r.read_s = Seconds(t0, Clock::now());
  return tests;
}

std::optional<double> Number(const nlohmann::ordered_json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? std::optional<double>(it->get<double>()) : std::nullopt;
}

Estimate EstimateOf(const nlohmann::ordered_json& q, const char* se_key) {
  Estimate e{Number(q, "value"), std::nullopt, std::nullopt, Number(q, se_key)};
  for (const auto& [key, v] : q.items())
    if (key.size() > 2 && key.compare(0, 2, "ci") == 0 && std::isdigit(static_cast<unsigned char>(key[2])) &&
        v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number()) {
      e.lo = v[0].get<double>();
      e.hi = v[1].get<double>();
    }
  return e;
}

std::string JoinedWarnings(const nlohmann::ordered_json& report) {
  std::string msg;
  if (report.contains("warnings"))
    for (const auto& w : report["warnings"]) msg += (msg.empty() ? "" : "; ") + w.get<std::string>();
  return msg;
}

}  // namespace twistfit::batch::detail
