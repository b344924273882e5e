#include "cli_common.h"

#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "twistfit/common/atomic_file.h"
#include "twistfit/common/error.h"
#include "twistfit/common/format.h"

namespace twistfit::cli {
namespace {

bool OnPath(const std::string& program) {
  const char* env = std::getenv("PATH");
  const std::string path = env ? env : "";
  for (std::size_t start = 0; start <= path.size();) {
    const auto colon = std::min(path.find(':', start), path.size());
    const std::string dir = colon > start ? path.substr(start, colon - start) : ".";
    if (::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
    start = colon + 1;
  }
  return false;
}

void CheckOne(const OutputPath& o) {
  namespace fs = std::filesystem;
  const std::string where = std::string(o.option) + " " + o.path + ": ";
  if (o.path == "-") {
    if (!o.stdout_ok)
      throw UsageError(std::string(o.option) + " -: this output cannot go to stdout; give a file name");
    return;
  }
  std::error_code ec;
  if (fs::is_directory(o.path, ec)) throw UsageError(where + "is a directory; give a file name");
  const fs::path parent = fs::path(o.path).parent_path();
  const fs::path dir = parent.empty() ? fs::path(".") : parent;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) throw UsageError(where + "the directory \"" + dir.string() + "\" does not exist");
  if (!fs::is_directory(st)) throw UsageError(where + "\"" + dir.string() + "\" is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw UsageError(where + "the directory \"" + dir.string() + "\" is not writable");
  if (o.program && !OnPath(o.program))
    throw UsageError(std::string(o.option) + " needs " + o.program + ", which is not on PATH (install it, or leave out " +
                     std::string(o.option) + ")");
}

struct UnitHint {
  Dimension d;
  const char* si_words;                  // how "a bare number is in ..." reads
  std::vector<const char*> suggestions;  // tried in order
};

const UnitHint* HintFor(Dimension d) {
  static const std::vector<UnitHint> kHints = {
      {Dimension::kLength, "metres", {"mm", "um", "cm"}},
      {Dimension::kForce, "newtons", {"mN", "kN"}},
      {Dimension::kPressure, "pascals", {"kPa", "MPa", "GPa"}},
      {Dimension::kViscosity, "Pa.s", {"mPa.s", "kPa.s"}},
      {Dimension::kTorque, "N.m", {"mN.m", "uN.m"}},
      {Dimension::kAngle, "radians", {"mrad", "deg"}},
      {Dimension::kAngularVelocity, "rad/s", {"mrad/s", "rpm"}},
      {Dimension::kTime, "seconds", {"ms", "min"}},
  };
  for (const auto& h : kHints)
    if (h.d == d) return &h;
  return nullptr;
}

}  // namespace

void CheckBareNumber(std::string_view option, std::string_view text, Dimension d, double lo, double hi) {
  const UnitHint* hint = HintFor(d);
  if (!hint || text.empty()) return;
  double v = 0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size()) return;  // has a unit (or is not a number)
  if (v >= lo && v <= hi) return;
  for (const char* unit : hint->suggestions) {
    const auto scale = UnitScale(unit, d);
    if (!scale || !(v * *scale >= lo && v * *scale <= hi)) continue;
    const std::string si(SiUnitName(d));
    std::string name(option);
    while (!name.empty() && name.front() == '-') name.erase(0, 1);
    throw UsageError(std::string(option) + " " + std::string(text) + ": a number without a unit is in " + hint->si_words +
                     ", so this is " + FormatHuman(v) + " " + si + ", outside the range of " + name + " [" +
                     FormatHuman(lo) + " " + si + ", " + FormatHuman(hi) + " " + si + "]; did you mean " +
                     std::string(option) + " " + std::string(text) + unit + "?");
  }
}

void CheckOutputPaths(std::initializer_list<OutputPath> outputs) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, std::string_view>> seen;  // (normalised path, option)
  for (const OutputPath& o : outputs) {
    if (o.path.empty()) continue;
    CheckOne(o);
    std::error_code ec;
    const std::string key = o.path == "-" ? "-" : fs::weakly_canonical(fs::absolute(o.path), ec).string();
    for (const auto& [k, opt] : seen)
      if (k == key)
        throw UsageError(std::string(opt) + " and " + std::string(o.option) +
                         (key == "-" ? " both write to stdout; send one of them to a file"
                                     : " name the same file \"" + o.path + "\"; give each its own"));
    seen.emplace_back(key, o.option);
  }
}

void WriteOutput(const std::string& path, std::string_view content) {
  if (path.empty() || path == "-") {
    std::fwrite(content.data(), 1, content.size(), stdout);
    std::fflush(stdout);
    return;
  }
  WriteFileAtomically(path, content);
}

void WriteTableAndJson(const std::string& table, const std::string& json, const std::string& json_path) {
  if (json_path == "-") {
    WriteOutput("-", json);
    std::fputs(table.c_str(), stderr);
  } else {
    std::fputs(table.c_str(), stdout);
    if (!json_path.empty()) WriteOutput(json_path, json);
  }
}

}  // namespace twistfit::cli
