#include "twistfit/io/number.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace twistfit::io {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool IEquals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

// Overflow or underflow? from_chars leaves the value untouched on result_out_of_range.
NumberStatus OutOfRange(const char* b, const char* e, double* out) {
  char buf[128];
  const std::size_t n = static_cast<std::size_t>(e - b);
  if (n >= sizeof buf) return NumberStatus::kBad;
  std::memcpy(buf, b, n);
  buf[n] = '\0';
  errno = 0;
  const double v = std::strtod(buf, nullptr);
  if (std::isinf(v)) return NumberStatus::kNonFinite;
  *out = v;
  return NumberStatus::kUnderflow;
}

}  // namespace

bool IsMissingToken(std::string_view t) {
  static constexpr std::string_view kTokens[] = {
      "",     "#N/A", "#N/A N/A", "#NA",  "-1.#IND", "-1.#QNAN", "-NaN", "-nan", "1.#IND",
      "1.#QNAN", "<NA>", "N/A",   "NA",   "NULL",    "NaN",      "None", "n/a",  "nan",
      "null", "--"};
  for (auto k : kTokens)
    if (IEquals(t, k)) return true;
  return false;
}

NumberStatus ParseNumber(std::string_view cell, char decimal, double* out) {
  std::string_view s = cell;
  if (!s.empty() && (s.front() == ' ' || s.back() == ' ' || s.front() == '\t' || s.back() == '\t'))
    s = Trim(s);
  if (s.empty()) return NumberStatus::kMissing;
  std::string_view num = s;
  if (num.front() == '+') num.remove_prefix(1);
  char buf[64];
  const char* b = num.data();
  const char* e = num.data() + num.size();
  if (decimal == ',') {
    if (num.size() >= sizeof buf) return NumberStatus::kBad;
    for (std::size_t i = 0; i < num.size(); ++i) {
      const char c = num[i];
      if (c == '.') return IsMissingToken(s) ? NumberStatus::kMissing : NumberStatus::kBad;
      buf[i] = c == ',' ? '.' : c;
    }
    b = buf;
    e = buf + num.size();
  }
  double v = 0;
  const auto r = std::from_chars(b, e, v);
  if (r.ptr == e && r.ec == std::errc()) {
    if (std::isnan(v)) return NumberStatus::kMissing;
    if (std::isinf(v)) return NumberStatus::kNonFinite;
    *out = v;
    return NumberStatus::kOk;
  }
  if (r.ptr == e && r.ec == std::errc::result_out_of_range) return OutOfRange(b, e, out);
  if (IsMissingToken(s)) return NumberStatus::kMissing;
  return NumberStatus::kBad;
}

bool LooksNumeric(std::string_view cell, char decimal) {
  double v;
  const NumberStatus st = ParseNumber(cell, decimal, &v);
  return st == NumberStatus::kOk || st == NumberStatus::kUnderflow;
}

}  // namespace twistfit::io
