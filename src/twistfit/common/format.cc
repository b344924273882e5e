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

// Exactly 8 digits of v < 10^8 at p (four pairs, 32-bit arithmetic).
void Write8(char* p, std::uint32_t v) {
  const std::uint32_t hi = v / 10000, lo = v % 10000;
  std::memcpy(p, kPairs + (hi / 100) * 2, 2);
  std::memcpy(p + 2, kPairs + (hi % 100) * 2, 2);
  std::memcpy(p + 4, kPairs + (lo / 100) * 2, 2);
  std::memcpy(p + 6, kPairs + (lo % 100) * 2, 2);
}

// The n decimal digits of d (n = DigitCount(d) <= 17 here) at out[0..n): the top ones by pairs,
// the rest in blocks of 8.
void WriteDigits(char* out, std::uint64_t d, int n) {
  char* p = out + n;
  while (n > 8) {
    const std::uint64_t q = d / 100000000;
    p -= 8;
    Write8(p, static_cast<std::uint32_t>(d - q * 100000000));
    d = q;
    n -= 8;
  }
  auto v = static_cast<std::uint32_t>(d);
  while (v >= 100) {
    p -= 2;
    std::memcpy(p, kPairs + (v % 100) * 2, 2);
    v /= 100;
  }
  if (v >= 10) {
    p -= 2;
    std::memcpy(p, kPairs + v * 2, 2);
  } else {
    *--p = static_cast<char>('0' + v);
  }
}

// std::to_chars' plain form: printf %f or %e style with the shortest digits, whichever is
// shorter, %f on a tie ([charconv.to.chars]). Value = digits x 10^q, n digits, no trailing zero.
char* Layout(char* out, std::uint64_t digits, int q) {
  const int n = DigitCount(digits);
  const int e = n + q - 1;  // exponent of the scientific form
  const int ae = e < 0 ? -e : e;
  const int sci_len = n + (n > 1) + 2 + (ae >= 100 ? 3 : 2);
  const int fixed_len = q >= 0 ? n + q : (e >= 0 ? n + 1 : n + 1 - e);
  if (sci_len < fixed_len) {
    char tmp[20];
    WriteDigits(tmp, digits, n);
    *out++ = tmp[0];
    if (n > 1) {
      *out++ = '.';
      out = std::copy(tmp + 1, tmp + n, out);
    }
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
  if (q >= 0) {  // digits then zeros (only small q get here: else %e is shorter)
    WriteDigits(out, digits, n);
    out += n;
    std::memset(out, '0', static_cast<std::size_t>(q));
    return out + q;
  }
  if (e >= 0) {  // the point inside the digits
    char tmp[20];
    WriteDigits(tmp, digits, n);
    std::memcpy(out, tmp, 20);  // (the caller's kFormatDoubleChars bytes cover 20 + 1)
    std::memcpy(out + e + 2, tmp + e + 1, 20 - static_cast<std::size_t>(e) - 1);
    out[e + 1] = '.';
    return out + n + 1;
  }
  // 0.000ddd
  const int zeros = -e - 1;
  out[0] = '0';
  out[1] = '.';
  std::memset(out + 2, '0', static_cast<std::size_t>(zeros));
  WriteDigits(out + 2 + zeros, digits, n);
  return out + 2 + zeros + n;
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

}  // namespace twistfit
