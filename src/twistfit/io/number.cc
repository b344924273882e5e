#include "twistfit/io/number.h"

#include "twistfit/io/number_scan.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstdint>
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

namespace internal {

// Clinger's fast path (W. D. Clinger, "How to read floating point numbers accurately", PLDI
// 1990): a cell [-]digits[.digits][(e|E)[+-]digits] whose significand m has at most 19 digits,
// m <= 2^53, and whose decimal exponent k is within +-22 is m * 10^k or m / 10^-k in one IEEE
// operation on two exact doubles, hence correctly rounded: the bits std::from_chars gives, at a
// fraction of its cost (rheometer cells are short decimals). False: not of that form, leave it
// to from_chars (which then also reports what is wrong).
// The first 8 bytes after the sign are scanned at once (SWAR): which bytes are digits, where the
// point is, and the value of up to 8 digits around it; a longer significand goes on byte by byte.
bool FastDecimal(const char* p, const char* e, double* out) {
  auto digit = [](char c) { return static_cast<unsigned>(c - '0') < 10; };
  const bool neg = p != e && *p == '-';
  p += neg;
  const std::uint64_t w = CellWord(p, e);
  const std::uint64_t y = w ^ 0x3030303030303030ull;  // digit bytes -> 0..9
  // (bytes past the cell are 0: non-digits)
  std::uint64_t nondigit = NonDigits(y);
  const int i1 = nondigit ? __builtin_ctzll(nondigit) / 8 : 8;  // digits before the first non-digit
  std::uint64_t m;
  long digits, frac = 0;
  bool point = false;
  if (i1 < 8 && static_cast<char>(w >> (8 * i1)) == '.') {
    point = true;
    nondigit &= nondigit - 1;
    const int i2 = nondigit ? __builtin_ctzll(nondigit) / 8 : 8;  // end of the fraction's digits
    const std::uint64_t below = (std::uint64_t{1} << (8 * i1)) - 1;
    m = DigitsValue((y & below) | ((y >> 8) & ~below), i2 - 1);  // the point taken out
    digits = i2 - 1;
    frac = i2 - 1 - i1;
    p += i2;
  } else {
    m = DigitsValue(y, i1);
    digits = i1;
    p += i1;
  }
  if (!point) {  // (8 digits and more to come)
    const char* const d0 = p;
    while (p != e && digit(*p)) m = m * 10 + static_cast<unsigned>(*p++ - '0');
    digits += p - d0;
    if (p != e && *p == '.') point = true, ++p;
  }
  if (point) {
    const char* const f0 = p;
    while (p != e && digit(*p)) m = m * 10 + static_cast<unsigned>(*p++ - '0');
    frac += p - f0;
    digits += p - f0;
  }
  if (digits == 0 || digits > 19) return false;
  long k = -frac;
  if (p != e) {
    if ((*p | 0x20) != 'e') return false;
    ++p;
    const bool eneg = p != e && *p == '-';
    p += (p != e && (*p == '-' || *p == '+'));
    const char* const x0 = p;
    long x = 0;
    for (; p != e && digit(*p); ++p)
      if (p - x0 < 5) x = x * 10 + (*p - '0');  // (longer exponents are refused below: no overflow)
    if (p != e || p == x0 || p - x0 > 4) return false;
    k += eneg ? -x : x;
  }
  if (m > (std::uint64_t{1} << 53)) return false;
  return ScaleExact(m, k, neg, out);
}


}  // namespace internal

namespace {
// Cells that are not plain decimals: spaces, '+', decimal ',', words, overflow.
[[gnu::noinline]] NumberStatus ParseOther(std::string_view cell, char decimal, double* out);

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
  // Most cells are plain decimals: tried first, as they stand (no spaces, no '+', decimal '.';
  // anything else takes the full route, which gives the same value for them).
  if (decimal != ',' && internal::ScanDecimal(cell.data(), cell.data() + cell.size(), out)) return NumberStatus::kOk;
  return ParseOther(cell, decimal, out);
}

namespace {
NumberStatus ParseOther(std::string_view cell, char decimal, double* out) {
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
  if (internal::FastDecimal(b, e, &v)) {  // finite by construction
    *out = v;
    return NumberStatus::kOk;
  }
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
}  // namespace

bool LooksNumeric(std::string_view cell, char decimal) {
  double v;
  const NumberStatus st = ParseNumber(cell, decimal, &v);
  return st == NumberStatus::kOk || st == NumberStatus::kUnderflow;
}

}  // namespace twistfit::io
