// Internal to the model layer: the `fast` evaluator's table (master_fast.cc evaluates it).
//
// 52 pieces of width 1/16 cover [0, 3.25]; each holds degree-11 interpolants (at Chebyshev
// nodes, stored as monomials in the local variable t in [-1, 1]) of {f (f/x on the first
// piece), f', f'', kp}, one V4 lane each. The coefficients come from the extended-precision exact
// curve (BuildFastTable, master_fast_build.cc), rounded once to double.
//
// Why the table is embedded: building it costs ~33 M instructions (long double cosl and the
// exact series at 624 nodes), 97 % of a small `predict` process. So it is built once at build
// time by the generator (master_fast_gen.cc, run by this directory's CMakeLists) and compiled in
// as hex-float constants (kFastTable, <build>/src/twistfit/model/master_fast_table.cc).
// tests/model/test_fast_table.cc checks that the embedded table is bit for bit the one
// BuildFastTable computes at run time.
#pragma once

namespace twistfit::model::internal {

inline constexpr double kFastInvWidth = 16;
inline constexpr int kFastPieces = static_cast<int>(3.25 * kFastInvWidth);
inline constexpr int kFastDegree = 11;
inline constexpr int kFastN = kFastDegree + 1;

// Four lanes per point, {f (f/x on the first piece), f', f'', kp} (GCC/Clang vector extension).
typedef double V4 __attribute__((vector_size(32)));

struct FastPiece {
  V4 c[kFastN];  // monomial coefficients in the local variable t in [-1, 1]
};

struct FastTable {
  FastPiece piece[kFastPieces];
};

// The table from the exact curve, computed now (~33 M instructions): for the generator and the
// test only; the evaluator reads kFastTable.
FastTable BuildFastTable();

// The table computed by the generator at build time (constant-initialised, read-only data).
extern const FastTable kFastTable;

}  // namespace twistfit::model::internal
