// The values the number printing tests compare with std::to_chars (test_format.cc, and
// test_format_portable.cc for format.cc's portable build), and that independent text: shared so
// both builds meet the same cases. Includes no twistfit header (test_format_portable.cc reads
// format.h under another namespace name).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace twistfit_test {

// The sanitizer build (ASan + UBSan, scripts/test.sh) meets every case of each kind but draws
// kCaseScale times fewer of the random ones (bit patterns, decimals, model-like values): it looks
// for memory errors and undefined behaviour, which the cases' kinds reach, and its run time is
// the suite's largest (these tests were ~65 s of CPU there at full size). The release build
// compares every value.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr int kCaseScale = 5;
#else
inline constexpr int kCaseScale = 1;
#endif
inline constexpr int kRandomBits = 2000000 / kCaseScale;  // ShortestCases' first values

// libstdc++'s std::to_chars (Ryu with its own layout): an implementation independent of the
// Dragonbox digits and the layout of format.cc, so the two must agree byte for byte.
inline std::string StdToChars(double v) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// The significant digits of a to_chars text padded with zeros to 17 ("-1.25e-05" ->
// "12500000000000000"): the first digit and the 16 that format.cc converts in one vector.
inline std::string PaddedDigits(const std::string& s) {
  std::string d;
  for (const char c : s) {
    if (c == 'e') break;
    if (c >= '0' && c <= '9' && !(d.empty() && c == '0')) d += c;
  }
  return d.empty() || d.size() > 17 ? "" : d + std::string(17 - d.size(), '0');
}

// Random bit patterns of every exponent (2M, first), short decimals as readers produce them (file
// value / 10^k), model-like values of every decade, integers, every power of ten and its
// neighbours (where the layout changes), powers of two, subnormals, the binades where interval
// ends are exact decimals, and halves (k + 0.5, k / 2^20: the shortest digits end in 5).
inline std::vector<double> ShortestCases() {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<double> values;
  for (int k = 0; k < kRandomBits; ++k) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    values.push_back(v);
  }
  for (int k = 0; k < 300000 / kCaseScale; ++k) {
    const double digits = std::round(unit(rng) * std::pow(10.0, 1 + k % 15));
    values.push_back((k % 2 ? -1 : 1) * digits / std::pow(10.0, k % 23));
    values.push_back(digits * std::pow(10.0, k % 30 - 15));
    values.push_back(unit(rng) * std::pow(10.0, k % 40 - 20));
  }
  for (int p = -323; p <= 308; ++p) {
    const double t = std::pow(10.0, p);
    for (double v : {t, std::nextafter(t, 0.0), std::nextafter(t, 1e300), 9.5 * t, 99999.5 * t}) values.push_back(v);
  }
  for (std::int64_t i = -5000; i < 5000; ++i) values.push_back(static_cast<double>((std::int64_t{1} << 53) + 2 * i));
  // Powers of two (significand bits all zero: Dragonbox's shorter interval, format.cc's Irregular
  // path) and their neighbours (the regular path next to it), the smallest normal, and integers
  // below 2^53 (the edge of the fast path), at random and small.
  for (int p = -1074; p <= 1023; ++p) {
    const double t = std::ldexp(1.0, p);
    for (double v : {t, std::nextafter(t, 0.0), std::nextafter(t, 1e308)}) values.push_back(v);
  }
  for (int k = 0; k < 20000; ++k) values.push_back(static_cast<double>(rng() >> (11 + k % 40)));
  for (int k = 1; k <= 2000; ++k) values.push_back(k);
  // Decimals of at most 8 digits (FormatDecimalTo's one-word path, format.cc Layout8) whose two
  // 4-digit halves take every value: "100.0xxxx" and "xxxx.5678", each layout's places.
  for (int x = 0; x < 10000; ++x) {
    values.push_back((10000000 + x) / 1e5);
    if (x >= 1000) values.push_back((x * 10000.0 + 5678) / 1e4);
    values.push_back((x + 1) / 1e7);
    values.push_back((x + 1) * 1e10);
  }
  // The binades from 2^40 to 2^56: the interval ends of a double there are decimals of 17 digits
  // or fewer, so Dragonbox's exact-endpoint cases (right endpoint excluded for an odd
  // significand, the left one included for an even one) occur; from 2^53 up std::to_chars prints
  // exact integers.
  for (int b = 40; b <= 56; ++b)
    for (int k = 0; k < 20000; ++k) values.push_back(std::ldexp(1.0 + static_cast<double>(rng() >> 12) * 0x1p-52, b));
  for (int k = 0; k < 20000; ++k) {
    const std::uint64_t r = rng();
    values.push_back(static_cast<double>(r >> 12) + 0.5);                  // k + 0.5 below 2^52
    values.push_back(static_cast<double>(r >> 40) * 0x1p-20);              // multiples of 2^-20
    const std::uint64_t sub = r >> 12;                                     // subnormals
    double v;
    std::memcpy(&v, &sub, sizeof v);
    values.push_back(v);
  }
  values.insert(values.end(), {0.0, -0.0, 5e-324, 2.2250738585072014e-308, 1e22, 1e23, 123456789012345680000.0,
                               std::numeric_limits<double>::max(), std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()});
  return values;
}

// ShortestCases with at most 500k of its random bit patterns (its first values; in the sanitizer
// build all of its 400k): the row and block tests run once per copy, and keep the suite's time
// (ASan build included) in seconds. Not fewer: test_format_portable.cc asserts that every value of
// every 4-digit group of the digits is seen in these cases, which the random patterns supply
// (with 100k, group 3 never held 199: seen).
inline constexpr int kLaneRandomBits = kRandomBits < 500000 ? kRandomBits : 500000;
inline std::vector<double> LaneCases() {
  std::vector<double> values = ShortestCases();
  values.erase(values.begin() + kLaneRandomBits, values.begin() + kRandomBits);
  return values;
}

}  // namespace twistfit_test
