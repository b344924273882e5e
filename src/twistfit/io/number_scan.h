// twistfit/io/number_scan.h — the inline fast path of ParseNumber (not installed; number.h is
// the contract). The step builder calls ScanDecimal for every used cell before ParseNumber, so
// the common cell costs no call: ScanDecimal(p, e, &v) true means ParseNumber(cell, '.', &v)
// gives kOk with these bits; false means "not decided here", never "bad".
#pragma once

#include <cstdint>
#include <cstring>

#include "twistfit/common/exact_pow10.h"

namespace twistfit::io::internal {

// Up to the first 8 bytes of [p, e) in one little-endian word, zeros past e: never a byte
// outside the cell is read (a cell may end the mapped file). Cells under 8 bytes are assembled
// from two overlapping loads (4 + 4 bytes, or three single bytes), which agree where they meet.
[[gnu::always_inline]] inline std::uint64_t CellWord(const char* p, const char* e) {
  const std::size_t n = static_cast<std::size_t>(e - p);
  std::uint64_t w = 0;
  if (n >= 8) {
    std::memcpy(&w, p, 8);
  } else if (n >= 4) {
    std::uint32_t lo, hi;
    std::memcpy(&lo, p, 4);
    std::memcpy(&hi, e - 4, 4);
    w = lo | (std::uint64_t{hi} << (8 * (n - 4)));
  } else if (n > 0) {
    w = std::uint64_t{static_cast<unsigned char>(p[0])} |
        std::uint64_t{static_cast<unsigned char>(p[n / 2])} << (8 * (n / 2)) |
        std::uint64_t{static_cast<unsigned char>(p[n - 1])} << (8 * (n - 1));
  }
  return w;
}

// The value of the first n (0..8) digits of y, whose bytes hold digit values 0..9 (y = word ^
// '0' in every byte), the first digit in the lowest byte: shifted so that the n digits fill the
// top bytes (zeros below are leading zeros), then pairs, quads and the two halves combined by
// multiplications (D. Lemire, "Quickly parsing eight digits", 2022; as in fast_float).
[[gnu::always_inline]] inline std::uint64_t DigitsValue(std::uint64_t y, int n) {
  if (n == 0) return 0;
  std::uint64_t v = y << (64 - 8 * n);
  v = v * 10 + (v >> 8);
  constexpr std::uint64_t kMask = 0x000000FF000000FFull;
  constexpr std::uint64_t kMul1 = 100 + (1000000ull << 32), kMul2 = 1 + (10000ull << 32);
  return (((v & kMask) * kMul1) + (((v >> 16) & kMask) * kMul2)) >> 32;
}


constexpr std::uint64_t kPow10Int[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};
constexpr std::uint64_t kHigh = 0x8080808080808080ull;

// The bytes of y (= word ^ '0' in every byte) that are no digit, y >= 10, by their high bit:
// (y | 0x80) - 10 keeps the high bit exactly then (no borrow crosses bytes), or y's own is set.
[[gnu::always_inline]] inline std::uint64_t NonDigits(std::uint64_t y) { return (((y | kHigh) - 0x0A0A0A0A0A0A0A0Aull) | y) & kHigh; }

using ::twistfit::ScaleExact;  // Clinger's step (common/exact_pow10.h)

// Clinger's fast path for any plain decimal cell (number.cc; FastDecimal's contract there).
bool FastDecimal(const char* p, const char* e, double* out);

// The common cell: [-]digits[.digits][(e|E)[+-]d[d[d]]] whose significand (with its point)
// lies in the first 8 bytes after the sign ("1004.64", "0.2", "1.000000e-03"), handled from one
// word, or whose point lies there and whose fraction goes on into the next 8 bytes
// ("0.000102153"), from two: m < 10^15 is exact, so with |k| <= 22 this is Clinger's correctly
// rounded value.
// Anything else goes to FastDecimal (a longer significand, a longer exponent) or returns false.
// kPadded: the caller guarantees that the 17 bytes from the cell's start are readable and that
// *e, the byte after the cell, is no digit (a delimiter, or the zeros after a padded copy of the
// line: StepBuilder::AddPlainRow). The words are then loaded whole, without CellWord's branches
// on the length, and give the same result: every run of digits the scan looks at stops at *e at
// the latest, and the bytes past it are shifted out (DigitsValue) or never looked at.
template <bool kPadded>
[[gnu::always_inline]] inline std::uint64_t ScanWord(const char* at, [[maybe_unused]] const char* e) {
  if constexpr (kPadded) {
    std::uint64_t w;
    std::memcpy(&w, at, 8);
    return w;
  } else {
    return CellWord(at, e);
  }
}
template <bool kPadded = false>
[[gnu::always_inline]] inline bool ScanDecimal(const char* p, const char* e, double* out) {
  auto word = [e](const char* at) { return ScanWord<kPadded>(at, e); };
  const char* const cell = p;
  const bool neg = p != e && *p == '-';
  p += neg;
  const std::size_t n = static_cast<std::size_t>(e - p);
  const std::uint64_t w = word(p);
  const std::uint64_t y = w ^ 0x3030303030303030ull;
  std::uint64_t nondigit = NonDigits(y);
  const std::size_t i1 = nondigit ? static_cast<std::size_t>(__builtin_ctzll(nondigit)) / 8 : 8;
  std::uint64_t m;
  std::size_t end;  // bytes of the significand
  long k = 0;
  if (i1 < 8 && i1 < n && static_cast<char>(w >> (8 * i1)) == '.') {  // (i1 = 8: no shift by 64)
    nondigit &= nondigit - 1;
    end = nondigit ? static_cast<std::size_t>(__builtin_ctzll(nondigit)) / 8 : 8;
    if (end == 1) return false;  // no digit
    const std::uint64_t below = (std::uint64_t{1} << (8 * i1)) - 1;
    m = DigitsValue((y & below) | ((y >> 8) & ~below), static_cast<int>(end - 1));
    k = -static_cast<long>(end - 1 - i1);
    if (end == 8 && n > 8) {  // the fraction goes on ("0.000102153"): up to 8 more digits from a second word
      const std::uint64_t y2 = word(p + 8) ^ 0x3030303030303030ull;
      const std::uint64_t nondigit2 = NonDigits(y2);
      const std::size_t d2 = nondigit2 ? static_cast<std::size_t>(__builtin_ctzll(nondigit2)) / 8 : 8;
      m = m * kPow10Int[d2] + DigitsValue(y2, static_cast<int>(d2));  // < 10^7 x 10^8 + 10^8: below 2^53
      k -= static_cast<long>(d2);
      end += d2;
    }
  } else {
    end = i1;
    if (end == 0) return false;  // no digit
    m = DigitsValue(y, static_cast<int>(end));
  }
  if (end < n) {  // an exponent, or more than the word holds
    const char* q = p + end;
    if ((*q | 0x20) != 'e') return FastDecimal(cell, e, out);
    if (e - q == 4) {  // "e+dd" / "e-dd" (printf %e, to_chars) from one 4-byte word
      std::uint32_t x4;
      std::memcpy(&x4, q, 4);
      const unsigned sign = (x4 >> 8) & 0xFF, d1 = ((x4 >> 16) & 0xFF) - '0', d2 = (x4 >> 24) - '0';
      if ((sign == '+' || sign == '-') && d1 < 10 && d2 < 10) {
        const long x = static_cast<long>(d1 * 10 + d2);
        return ScaleExact(m, k + (sign == '-' ? -x : x), neg, out);
      }
    }
    ++q;
    const bool eneg = q != e && *q == '-';
    q += (q != e && (*q == '-' || *q == '+'));
    if (q == e || e - q > 3) return FastDecimal(cell, e, out);
    long x = 0;
    for (; q != e; ++q) {
      if (static_cast<unsigned>(*q - '0') >= 10) return false;
      x = x * 10 + (*q - '0');
    }
    k += eneg ? -x : x;
  }
  return ScaleExact(m, k, neg, out);
}

// The common short cells, [-]digits[.digits] of at most 8 bytes after the sign ("1004.64",
// "0.2", "0", "20.0367"), optionally followed by e+dd / e-dd when the cell is longer than 8
// bytes ("1.000000e-03", printf's %e), in about half of ScanDecimal's instructions: the
// significand shifted to the top of its word (the bytes below become leading zeros), the point,
// if any, taken out by one shift of the digits before it, all 8 digit bytes combined at once.
// Padded form only (the caller's guarantee of ScanDecimal<true>). True: *out holds the bits
// ScanDecimal gives (the same m and k into the same Clinger step); false: not such a cell,
// ScanDecimal<true> decides it.
[[gnu::always_inline]] inline bool ScanShortDecimal(const char* p, const char* e, double* out) {
  const bool neg = *p == '-';  // (readable even when the cell is empty: padded)
  p += neg;
  std::size_t n = static_cast<std::size_t>(e - p);
  long x = 0;  // the exponent
  const bool exp = n > 8;
  if (exp) {  // "e+dd" / "e-dd" after at most 8 bytes
    if (n > 12) return false;
    std::uint32_t x4;
    std::memcpy(&x4, e - 4, 4);
    const unsigned sign = (x4 >> 8) & 0xFF, d1 = ((x4 >> 16) & 0xFF) - '0', d2 = (x4 >> 24) - '0';
    if (((x4 & 0xFF) | 0x20) != 'e' || (sign != '+' && sign != '-') || d1 >= 10 || d2 >= 10) return false;
    x = static_cast<long>(d1 * 10 + d2);
    if (sign == '-') x = -x;
    n -= 4;
  }
  if (n - 1 >= 8) return false;  // empty, or longer than a word
  std::uint64_t w;
  std::memcpy(&w, p, 8);
  const std::uint64_t y = (w ^ 0x3030303030303030ull) << (8 * (8 - n));  // the significand in the top n bytes
  const std::uint64_t nondigit = NonDigits(y);
  std::uint64_t digits = y;
  int frac = 0;
  if (nondigit != 0) {
    if ((nondigit & (nondigit - 1)) != 0 || n < 2) return false;  // two non-digits; "." alone
    const int at = __builtin_ctzll(nondigit) / 8;  // its byte
    if (static_cast<std::uint8_t>(y >> (8 * at)) != ('.' ^ '0')) return false;
    const std::uint64_t below = (std::uint64_t{1} << (8 * at)) - 1;  // the digits before the point
    digits = ((y & below) << 8) | (y & (~below << 8));               // moved up over it
    frac = 7 - at;
  }
  const std::uint64_t m = DigitsValue(digits, 8);  // < 10^8
  if (exp) return ScaleExact(m, x - frac, neg, out);
  double v = static_cast<double>(m);
  if (frac != 0) v /= ::twistfit::kExactPow10[frac];  // (ScaleExact's division; 0 stays 0)
  *out = neg ? -v : v;
  return true;
}

}  // namespace twistfit::io::internal
