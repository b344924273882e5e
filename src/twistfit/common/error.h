// twistfit/common/error.h — errors as values with a location.
//
// Contract: library code never prints and never exits. Input problems are reported as
// `InputError` (thrown at the point of detection and caught once, in apps/twistfit/main.cc),
// whose what() reads `FILE:LINE:COL: what was expected, what was found`. LINE and COL are
// 1-based; 0 means "not applicable" and is omitted from the message. Usage problems
// (a bad option value) are `UsageError`. Both map to exit code 2 (../shared/docs/cli.md).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace twistfit {

struct Location {
  std::string file;        // as the user named it; empty for command-line values
  std::uint64_t line = 0;  // 1-based physical line, 0 = none
  std::uint64_t col = 0;   // 1-based column (field index), 0 = none
};

// "file:line:col: " (parts that are empty/0 are left out; nothing at all for an empty location).
std::string FormatLocation(const Location& loc);

class InputError : public std::runtime_error {
 public:
  InputError(Location loc, const std::string& message);
  const Location& location() const noexcept { return loc_; }
  const std::string& message() const noexcept { return message_; }

 private:
  Location loc_;
  std::string message_;
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace twistfit
