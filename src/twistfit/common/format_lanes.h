// twistfit/common/format_lanes.h — internal to common/format.cc (and its tests): the shortest
// decimal digits of up to 8 doubles at once, one number per 64-bit lane of an AVX-512 register.
//
// Contract: LaneDigits(v, n, out) looks at v[0 .. n-1] (n <= 8) and returns a mask whose bit i is
// set when lane i was done: v[i] is a normal double of magnitude below 2^53 whose significand bits
// are not all zero (what format.cc calls Regular), and the one 64 x 128-bit product at the scale
// 10^floor(e2 log10 2) settled its shortest digits with a margin (Schubfach's idea, the same
// arithmetic as the scalar FastDigits of branch tfmt-fastcore: see format_lanes.cc): the shortest
// round-trip digits of |v[i]|, the closest when several are shortest, the digits std::to_chars
// prints. They are given laid out for format.cc's Place: out->first[i] the first digit (1-9),
// out->rest[i] the next 16 in ASCII (zeros after the last significant one), out->n[i] the count of
// significant digits (1 ... 17), out->e[i] the exponent of the scientific form (|v| = d.ddd x 10^e).
// A lane whose bit is clear (0, subnormal, power of two, >= 2^53, non-finite, or a decision within
// the margin: ties and interval ends at exact decimals, ~0.07 % of random values) is for the scalar
// code (Dragonbox); its out fields are unspecified.
// Needs AVX-512 F, DQ, BW and CD (LaneDigitsAvailable()); calling it on a CPU without them is
// undefined. Thread-safe: the table of powers of ten is built on the first call (a function-local
// static).
#pragma once

#include <cstddef>
#include <cstdint>

namespace twistfit::format_lanes {

struct Digits8 {
  char rest[8][16];
  std::int64_t first[8];
  std::int64_t n[8];
  std::int64_t e[8];
};

bool LaneDigitsAvailable();  // the CPU has AVX-512 F, DQ, BW and CD (cpuid, once per process)
unsigned LaneDigits(const double* v, std::size_t n, Digits8* out);
// The same contract (the same mask, the same fields for the lanes done) in two halves of 4 lanes
// of an AVX2 ymm: for CPUs without AVX-512. Needs AVX2 (LaneDigits256Available()).
bool LaneDigits256Available();
unsigned LaneDigits256(const double* v, std::size_t n, Digits8* out);

}  // namespace twistfit::format_lanes
