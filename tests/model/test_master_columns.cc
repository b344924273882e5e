// Protects EvaluateMasterColumns (master_curve.h), the form the fit's point loop reads: it must
// give the bits of the batch form EvaluateMaster(e, x, out) (f, f' and f'', the sign of a zero
// included), with and without f'', in every compiled copy of `fast`'s loop (portable SSE2; AVX2
// with blocks of 4 points a ymm; AVX-512 with blocks of 8 a zmm; model::SimdCopy). A copy the
// CPU lacks is skipped (GTEST_SKIP, saying so). The batch form is the reference: it evaluates
// point by point (FastMasterInline, no blocks), and test_master_accuracy holds it to the mpmath
// table and to the scalar form.
//
// The block path takes the leading lanes of a block that lie in lane 0's piece of the table, one
// point a lane with the piece's coefficients broadcast: the points below put blocks on every
// piece, straddling piece ends at every lane, in piece 0 (f = x v there) with +-0 and
// subnormals, with signs mixed inside a block, across the tail at 3.25 (glibc exp, scalar),
// NaN, +-inf and -0 at every lane of a block, descending and oscillating runs, and every short
// length 1..40 (the last, partial block: lanes past the end must be neither read into a result
// nor written, which the sentinels after the arrays check).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "reference_table.h"
#include "twistfit/model/master_curve.h"

namespace twistfit::model {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

const char* CopyName(SimdCopy c) {
  return c == SimdCopy::kPortable ? "portable" : c == SimdCopy::kAvx2 ? "AVX2" : c == SimdCopy::kAvx512 ? "AVX-512" : "best";
}

// The columns of xs through `copy` against the batch form, bit for bit; the arrays are followed
// by sentinels that must stay untouched. Returns the number of points that differ.
long CompareColumns(Evaluator e, const std::vector<double>& xs, SimdCopy copy, const std::string& what) {
  const std::size_t n = xs.size();
  std::vector<MasterPoint> out(n);
  EvaluateMaster(e, xs, out);
  long bad = 0;
  for (const bool with_f2 : {true, false}) {
    constexpr std::size_t kPad = 9;  // more than a block past the end
    std::vector<double> f(n + kPad, 7.0), f1(n + kPad, 7.0), f2(n + kPad, 7.0);
    EvaluateMasterColumns(e, xs, f.data(), f1.data(), with_f2 ? f2.data() : nullptr, copy);
    for (std::size_t i = 0; i < n + kPad; ++i) {
      const bool ok = i >= n ? f[i] == 7.0 && f1[i] == 7.0 && f2[i] == 7.0
                             : Bits(f[i]) == Bits(out[i].f) && Bits(f1[i]) == Bits(out[i].dfdx) &&
                                   (!with_f2 ? f2[i] == 7.0 : Bits(f2[i]) == Bits(out[i].d2fdx2));
      if (!ok && bad++ < 5)
        ADD_FAILURE() << EvaluatorName(e) << ", " << CopyName(copy) << (with_f2 ? ", with f''" : ", no f''") << ", "
                      << what << ": columns differ from the batch form at point " << i << " of " << n
                      << (i < n ? " (x = " + std::to_string(xs[i]) + ")" : std::string(" (past the end)")) << ": f "
                      << f[i] << " / " << (i < n ? out[i].f : 7.0) << ", f' " << f1[i] << " / "
                      << (i < n ? out[i].dfdx : 7.0) << ", f'' " << f2[i] << " / " << (i < n ? out[i].d2fdx2 : 7.0);
    }
  }
  return bad;
}

// The reference table's x, every piece of `fast`'s table at its ends and inside, the tail up to
// the plateau at 400 and beyond, negatives, +-0, a subnormal, +-inf and NaN, in an order that
// puts every kind of point beside every other (the AVX2 copy pairs neighbours), an odd count.
std::vector<double> MixedPoints() {
  std::vector<double> xs;
  std::string err;
  for (const testing::RefRow& r : testing::LoadReference(testing::ReferencePath(), &err)) xs.push_back(r.x);
  EXPECT_FALSE(xs.empty()) << err;
  for (int i = 0; i <= 52 * 16; ++i) {  // every piece (width 1/16) at 16 points, and its ends
    const double x = i / 256.0;
    for (const double v : {x, std::nextafter(x, 0.0), std::nextafter(x, 10.0)}) xs.push_back(v), xs.push_back(-v);
  }
  for (int i = 0; i < 400; ++i) xs.push_back(3.25 + i * 0.0625), xs.push_back(-(3.3 + i));  // the tail
  for (const double v : {0.0, -0.0, 1e-310, -1e-310, 399.999, 400.0, 1e6, -1e300, HUGE_VAL, -HUGE_VAL, kNaN, -kNaN})
    xs.push_back(v);
  const std::vector<double> kinds{0.01, -0.3, 0.05, 1.7, 3.2, 3.3, -50, 500, 0.0, -0.0, HUGE_VAL, kNaN};
  for (const double a : kinds)
    for (const double b : kinds) xs.push_back(a), xs.push_back(b);
  if (xs.size() % 2 == 0) xs.push_back(0.7);
  return xs;
}

// Runs of points as a fit's are: ramps over [0, 5] at several densities (1 to 40 points a piece:
// blocks straddle piece ends at every lane) ascending and descending, piece 0 alone with +-0,
// subnormals and signs mixed, a ramp crossing zero, and an oscillation.
std::vector<std::vector<double>> Runs() {
  std::vector<std::vector<double>> runs;
  for (const int per_piece : {1, 3, 5, 7, 8, 9, 13, 16, 40}) {
    std::vector<double> up, down;
    for (int i = 0; i < 80 * per_piece; ++i) up.push_back(5.0 * i / (80.0 * per_piece));
    down.assign(up.rbegin(), up.rend());
    runs.push_back(up), runs.push_back(down);
  }
  std::vector<double> p0{0.0, -0.0, 1e-310, -1e-310, 5e-324, -5e-324, 1e-300, 1e-20};
  for (int i = 0; i < 40; ++i) p0.push_back((i % 3 == 0 ? -1 : 1) * i / 650.0);  // |x| < 1/16
  runs.push_back(p0);
  std::vector<double> cross, osc;
  for (int i = -200; i <= 200; ++i) cross.push_back(i / 640.0);  // through zero: pieces 0..4, both signs
  for (int i = 0; i < 2000; ++i) osc.push_back(4.0 * std::sin(i * 0.013));
  runs.push_back(cross), runs.push_back(osc);
  return runs;
}

void ExpectColumnsEqualBatch(SimdCopy copy) {
  if (!CpuHasCopy(copy)) {
    GTEST_SKIP() << "this CPU has no " << CopyName(copy) << ": that copy is not tested here";
  }
  for (Evaluator e : {Evaluator::kFast, Evaluator::kExact, Evaluator::kSeries})
    EXPECT_EQ(CompareColumns(e, MixedPoints(), copy, "mixed points"), 0);
  long bad = 0;
  int r = 0;
  for (const std::vector<double>& run : Runs()) {
    ++r;
    bad += CompareColumns(Evaluator::kFast, run, copy, "run " + std::to_string(r));
    // A NaN, +inf, -inf, -0 and an off-table point at each lane of the run's first blocks.
    for (const double odd : {kNaN, HUGE_VAL, -HUGE_VAL, -0.0, 3.5, -1e300})
      for (std::size_t q = 0; q < 17 && q < run.size(); ++q) {
        std::vector<double> v = run;
        v[q] = odd;
        bad += CompareColumns(Evaluator::kFast, v, copy, "run " + std::to_string(r) + " with " + std::to_string(odd));
      }
    // Every short length, from several starts: the last, partial block.
    for (std::size_t n = 1; n <= 40 && n <= run.size(); ++n)
      for (const std::size_t s0 : {std::size_t{0}, run.size() / 3})
        if (s0 + n <= run.size())
          bad += CompareColumns(Evaluator::kFast, std::vector<double>(run.begin() + s0, run.begin() + s0 + n), copy,
                                "run " + std::to_string(r) + " of length " + std::to_string(n));
    if (bad > 20) break;  // enough said
  }
  EXPECT_EQ(bad, 0);
}

TEST(MasterEdges, ColumnsEqualBatch) {  // the copy run by default, whichever this CPU has
  ExpectColumnsEqualBatch(SimdCopy::kBest);
}
TEST(MasterEdges, ColumnsEqualBatchPortable) { ExpectColumnsEqualBatch(SimdCopy::kPortable); }
TEST(MasterEdges, ColumnsEqualBatchAvx2) { ExpectColumnsEqualBatch(SimdCopy::kAvx2); }
TEST(MasterEdges, ColumnsEqualBatchAvx512) { ExpectColumnsEqualBatch(SimdCopy::kAvx512); }

}  // namespace
}  // namespace twistfit::model
