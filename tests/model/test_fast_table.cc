// Protects: the `fast` evaluator's table compiled into the library (kFastTable, written by the
// build-time generator master_fast_gen.cc as hex floats) is bit for bit the table that
// BuildFastTable computes from the exact curve in this process. It fails if the generated source
// is stale, hand-edited, or lost bits in printing/parsing (%a), or if the generator was built
// with flags that change the extended-precision arithmetic. The accuracy of the values
// themselves is test_master_accuracy's job (against the 25-digit reference table).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "twistfit/model/master_fast_internal.h"

namespace twistfit::model::internal {
namespace {

std::uint64_t Bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

TEST(FastTable, EmbeddedEqualsBuiltAtRunTimeBitForBit) {
  const FastTable built = BuildFastTable();
  int differ = 0, nonzero = 0;
  for (int p = 0; p < kFastPieces; ++p) {
    for (int k = 0; k < kFastN; ++k) {
      for (int q = 0; q < 4; ++q) {
        const double want = built.piece[p].c[k][q], got = kFastTable.piece[p].c[k][q];
        nonzero += want != 0;
        if (Bits(want) != Bits(got) && differ++ < 5) {
          ADD_FAILURE() << "piece " << p << " coefficient " << k << " lane " << q << ": embedded "
                        << std::hexfloat << got << ", built " << want;
        }
      }
    }
  }
  EXPECT_EQ(differ, 0) << "of " << kFastPieces * kFastN * 4 << " coefficients";
  // Not a comparison of two empty tables: the f lane's constant term is f (or f/x) > 0 on
  // every piece, so at least one coefficient per piece is non-zero.
  EXPECT_GE(nonzero, kFastPieces);
}

}  // namespace
}  // namespace twistfit::model::internal
