#include "twistfit/common/format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string_view>

// Dragonbox (Junekey Jeon, 2020) as shipped inside {fmt} (header-only here, so no shared
// library): the shortest decimal significand and exponent that round-trip, the closest one when
// several are shortest, ties to even: the digits std::to_chars(first, last, double) prints, at
// about a third of its cost in libstdc++ 12 (Ryu plus its own layout). The full table of powers
// of ten (~10 KiB) instead of the compressed one: a fifth faster per number.
#ifndef FMT_HEADER_ONLY  // (fmt::fmt-header-only defines it)
#define FMT_HEADER_ONLY
#endif
#define FMT_USE_FULL_CACHE_DRAGONBOX 1
#include <fmt/format.h>

namespace twistfit {
namespace {

constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

constexpr std::uint64_t kPow10[] = {1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull, 10000000ull,
                                    100000000ull, 1000000000ull, 10000000000ull, 100000000000ull,
                                    1000000000000ull, 10000000000000ull, 100000000000000ull,
                                    1000000000000000ull, 10000000000000000ull, 100000000000000000ull,
                                    1000000000000000000ull, 10000000000000000000ull};

// Decimal digits of d >= 1: log10 from the bit length (1233/4096 ~ log10 2), then one compare.
int DigitCount(std::uint64_t d) {
  const int bits = 64 - __builtin_clzll(d);
  const int guess = (bits * 1233) >> 12;
  return guess + (d >= kPow10[guess]);
}

// Two numbers below 10^4 -> their 8 ASCII digits (hi first) in one 64-bit word, all four
// pairs and all eight digits at once in 16-bit and 8-bit lanes (P. Khuong's method, as
// described by D. Lemire, "Converting integers to fix-digit representations quickly", 2021):
// x/100 = (x * 10486) >> 20 and y/10 = (y * 103) >> 10 are exact in these ranges.
std::uint64_t EightDigits(std::uint64_t hi, std::uint64_t lo) {
  const std::uint64_t merged = hi | (lo << 32);
  const std::uint64_t top = ((merged * 10486) >> 20) & ((std::uint64_t{0x7F} << 32) | 0x7F);
  const std::uint64_t bot = merged - 100 * top;
  const std::uint64_t hundreds = (bot << 16) + top;
  std::uint64_t tens = (hundreds * 103) >> 10;
  tens &= 0x000F000F000F000Full;
  tens += (hundreds - 10 * tens) << 8;
  return tens + 0x3030303030303030ull;
}

void Store8(char* p, std::uint64_t w) { std::memcpy(p, &w, 8); }

// std::to_chars' plain form: printf %f or %e style with the shortest digits, whichever is
// shorter, %f on a tie ([charconv.to.chars]). Value = digits x 10^q, n digits, no trailing zero.
// The digits are scaled to exactly 17 (digits x 10^(17-n): the significant ones first, then
// zeros; with n <= 9 the last eight are zeros without arithmetic) and kept in registers, the first one and two words of eight, which are stored where
// the layout wants them: no reload of text just written (a store-to-load stall), and words may
// run past the returned end (kFormatDoubleChars leaves room: those bytes are scratch).
char* Layout(char* out, std::uint64_t digits, int q) {
  const int n = DigitCount(digits);
  const int e = n + q - 1;  // exponent of the scientific form
  const int ae = e < 0 ? -e : e;
  const int sci_len = n + (n > 1) + 2 + (ae >= 100 ? 3 : 2);
  const int fixed_len = q >= 0 ? n + q : (e >= 0 ? n + 1 : n + 1 - e);
  char c0;
  std::uint64_t a, b;
  if (n <= 9) {  // few digits (values read from files: "0.005", "20.0367"): one word, then zeros
    const std::uint64_t d9 = digits * kPow10[9 - n];
    c0 = static_cast<char>('0' + d9 / 100000000);
    const std::uint64_t rest = d9 % 100000000;
    a = EightDigits(rest / 10000, rest % 10000);
    b = 0x3030303030303030ull;
  } else {
    const std::uint64_t d17 = digits * kPow10[17 - n];
    c0 = static_cast<char>('0' + d17 / 10000000000000000ull);
    const std::uint64_t rest = d17 % 10000000000000000ull;
    const std::uint64_t hi = rest / 100000000, lo = rest % 100000000;
    a = EightDigits(hi / 10000, hi % 10000);
    b = EightDigits(lo / 10000, lo % 10000);
  }
  if (sci_len < fixed_len) {
    out[0] = c0;
    out[1] = '.';
    Store8(out + 2, a);
    Store8(out + 10, b);
    out += n > 1 ? n + 1 : 1;
    *out++ = 'e';
    *out++ = e < 0 ? '-' : '+';
    if (ae >= 100) {
      *out++ = static_cast<char>('0' + ae / 100);
      std::memcpy(out, kPairs + (ae % 100) * 2, 2);
    } else {
      std::memcpy(out, kPairs + ae * 2, 2);
    }
    return out + 2;
  }
  if (q >= 0) {  // the digits and their zeros (n + q <= 16: only values below 2^53 get here)
    out[0] = c0;
    Store8(out + 1, a);
    Store8(out + 9, b);
    return out + n + q;
  }
  if (e >= 0) {  // the point after digit e + 1 (e <= 15): the digits, then the fraction again, shifted
    out[0] = c0;
    Store8(out + 1, a);
    Store8(out + 9, b);
    out[e + 1] = '.';
    const int j = 8 * e;  // bit offset of the fraction's first digit in (a, b)
    const std::uint64_t w0 = j == 0 ? a : j < 64 ? (a >> j) | (b << (64 - j)) : b >> (j - 64);
    const std::uint64_t w1 = j == 0 ? b : j < 64 ? b >> j : 0;
    Store8(out + e + 2, w0);
    Store8(out + e + 10, w1);
    return out + n + 1;
  }
  // 0.000ddd (at most 3 zeros here: else %e is shorter)
  const int zeros = -e - 1;
  std::memcpy(out, "0.0000", 6);
  out += 2 + zeros;
  out[0] = c0;
  Store8(out + 1, a);
  Store8(out + 9, b);
  return out + n;
}

}  // namespace

char* FormatDoubleTo(char* out, double v) {
  if (!std::isfinite(v)) {
    const std::string_view name = std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf";
    return std::copy(name.begin(), name.end(), out);
  }
  if (std::signbit(v)) *out++ = '-';
  const double a = std::fabs(v);
  if (a == 0) {
    *out = '0';
    return out + 1;
  }
  // At and above 2^53 std::to_chars prints the exact integer where %f wins (a few values with
  // q > 0): leave those to it.
  if (a >= 9007199254740992.0) return std::to_chars(out, out + kFormatDoubleChars, a).ptr;
  const auto d = fmt::detail::dragonbox::to_decimal(a);
  return Layout(out, d.significand, d.exponent);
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

std::string FormatSignificant(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace twistfit
