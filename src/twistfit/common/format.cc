#include "twistfit/common/format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>

namespace twistfit {

char* FormatDoubleTo(char* out, double v) {
  if (std::isfinite(v)) return std::to_chars(out, out + kFormatDoubleChars, v).ptr;
  const std::string_view name = std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf";
  return std::copy(name.begin(), name.end(), out);
}

std::string FormatDouble(double v) {
  char buf[kFormatDoubleChars];
  return std::string(buf, FormatDoubleTo(buf, v));
}

std::string FormatHuman(double v) {
  if (!std::isfinite(v)) return FormatDouble(v);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  std::string s = buf;
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  // "e+09" -> "e9", "e-06" -> "e-6"
  std::string exp = s.substr(e + 1);
  const bool neg = exp[0] == '-';
  if (exp[0] == '+' || exp[0] == '-') exp.erase(0, 1);
  exp.erase(0, std::min(exp.find_first_not_of('0'), exp.size() - 1));
  return s.substr(0, e + 1) + (neg ? "-" : "") + exp;
}

}  // namespace twistfit
