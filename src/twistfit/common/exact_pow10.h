// Clinger's fast path between decimal and binary (W. D. Clinger, "How to read floating point
// numbers accurately", PLDI 1990): 10^0 .. 10^22 are exact doubles (5^22 < 2^53), so one IEEE
// multiplication or division of an exact double by one of them is the correctly rounded result.
// Used both ways: reading decimals (io/number_scan.h) and checking that a double is a short
// decimal before printing it (common/format.cc, FormatDecimalTo).
#pragma once

#include <cstdint>

namespace twistfit {

inline constexpr double kExactPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                         1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// (neg ? -1 : 1) m 10^k for m <= 2^53 (an exact double) and |k| <= 22 (10^|k| exact) in one
// correctly rounded IEEE operation; false outside that range (m = 0: any k).
[[gnu::always_inline]] inline bool ScaleExact(std::uint64_t m, long k, bool neg, double* out) {
  double v = static_cast<double>(m);
  if (m != 0) {
    if (k < -22 || k > 22) return false;
    v = k < 0 ? v / kExactPow10[-k] : v * kExactPow10[k];
  }
  *out = neg ? -v : v;
  return true;
}

}  // namespace twistfit
