// twistfit/fit/gram.h — internal to the fit layer (solve.cc): the dot products the compressed
// cost function (AllResiduals::CholeskyCompress) forms at every evaluation, in one pass.
//
// For m columns c_0..c_{m-1} and a vector s, n rows each: cs[k] = c_k . s and, for l <= k,
// cc[k m + l] = c_k . c_l. Each sum runs in the order of Eigen's dot product with two-double
// packets (Eigen 3.4, Redux.h, the portable SSE2 build): four running sums over the rows i = j
// mod 4 (started by the first four products), then (sum_0 + sum_2) and (sum_1 + sum_3), each
// with the product of one more row when n mod 4 >= 2, their sum, and the last row when n is odd
// (n < 4: the products in row order, as Eigen's short vectors). So there it gives the bits of the
// m (m + 3)/2 calls of Eigen's dot it replaces, reading every column once instead of m + 1 times.
// (A build whose Eigen uses wider packets sums in another order there: both are the same sums to
// rounding.) Compiled for the portable baseline and for AVX2 (run-time dispatch, no FMA: the same
// bits); portable_only (tests): the portable copy on an AVX2 machine.
#pragma once

#include <cstddef>

namespace twistfit::fit::internal {

inline constexpr int kGramMaxColumns = 6;

// False (nothing written) when m is outside 1..kGramMaxColumns: the caller uses Eigen's dot.
bool GramDots(const double* const* c, int m, const double* s, std::size_t n, double* cs, double* cc,
              bool portable_only = false);

}  // namespace twistfit::fit::internal
