#include "twistfit/common/error.h"

namespace twistfit {

std::string FormatLocation(const Location& loc) {
  std::string out;
  if (!loc.file.empty()) out += loc.file;
  if (loc.line > 0) {
    if (!out.empty()) out += ':';
    out += std::to_string(loc.line);
    if (loc.col > 0) {
      out += ':';
      out += std::to_string(loc.col);
    }
  }
  if (!out.empty()) out += ": ";
  return out;
}

namespace {
std::string Join(const Location& loc, const std::string& message) {
  std::string out = FormatLocation(loc);
  out.append(message);
  return out;
}
}  // namespace

InputError::InputError(Location loc, const std::string& message)
    : std::runtime_error(Join(loc, message)), loc_(std::move(loc)), message_(message) {}

}  // namespace twistfit
