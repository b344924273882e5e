// Protects the portable build of common/format.cc: what a CPU without SSE2 and without the lanes
// compiles (arm64 and the rest: format.cc's #else digit writer, Digits16 as two words of
// EightDigits, its SignificantDigits by leading zero bytes; format_lanes.cc's #else, no lanes).
// The suite's binaries are x86-64 builds, which never compile it, so tests/common/CMakeLists.txt
// builds format.cc and format_lanes.cc once more as such a CPU would (-U__SSE2__,
// TWISTFIT_FORMAT_NO_LANES), their names moved to namespace twistfit_portable to link beside
// twistfit::common's. Through that object: FormatDoubleTo and FormatDecimalTo give std::to_chars'
// text for the comparison's values (format_cases.h LaneCases: 1.4 M, every value of every
// 4-digit group of the 16 digits after the first seen), and FormatCellsTo, FormatDecimalCellsTo
// and FormatRowBlockTo write rows and blocks of them as the cells' to_chars texts. Fails with the
// portable SixteenDigits' halves swapped or a split by 1000, SignificantDigits off by one, or
// Store16's second word at p + 7 (tried).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "format_cases.h"

// format.h's declarations under the portable object's namespace (nothing here includes it as is).
#define twistfit twistfit_portable
#include "twistfit/common/format.h"
#undef twistfit

namespace twistfit_portable {
namespace {
using twistfit_test::LaneCases;
using twistfit_test::PaddedDigits;
using twistfit_test::StdToChars;

// (the buffers poisoned first: a byte the function should have written but did not shows as 'x')
std::string To(double v, bool decimal) {
  char buf[kFormatDoubleChars];
  std::memset(buf, 'x', sizeof buf);
  return std::string(buf, decimal ? FormatDecimalTo(buf, v) : FormatDoubleTo(buf, v));
}

TEST(FormatPortable, HasNoLanes) {
  EXPECT_FALSE(FormatCopyAvailable(FormatCopy::kLanes512));
  EXPECT_FALSE(FormatCopyAvailable(FormatCopy::kLanes256));
}

TEST(FormatPortable, SameTextAsStdToChars) {
  std::vector<std::vector<bool>> groups(4, std::vector<bool>(10000, false));  // [group][value] seen
  for (const double v : LaneCases()) {
    const std::string expected = std::isnan(v) ? "nan" : StdToChars(v);
    ASSERT_EQ(To(v, false), expected);
    ASSERT_EQ(To(v, true), expected);
    const std::string d = PaddedDigits(expected);
    for (std::size_t g = 0; g < 4 && !d.empty(); ++g)
      groups[g][static_cast<std::size_t>(std::stoi(d.substr(1 + 4 * g, 4)))] = true;
  }
  for (std::size_t g = 0; g < 4; ++g)
    for (std::size_t x = 0; x < 10000; ++x)
      ASSERT_TRUE(groups[g][x]) << "group " << g << " never held " << x;
}

// Rows of 1 ... 8 cells (now and then a cell repeating the row before: the memo's copy) and the
// same rows as blocks of 8: each cell std::to_chars' text (the decimal form: ",v" per cell). The
// cases with a fifth of their random bit patterns (100k; the digits themselves are the test above's).
TEST(FormatPortable, RowsAndBlocksAreToCharsText) {
  std::vector<double> values = LaneCases();
  values.erase(values.begin() + twistfit_test::kLaneRandomBits / 5, values.begin() + twistfit_test::kLaneRandomBits);
  RowMemo memo, decimal_memo, block_memo;
  std::vector<char> out(RowMemo::kBlockRows * (RowMemo::kCells * (kFormatDoubleChars + 1) + 1));
  double block[RowMemo::kCells * RowMemo::kBlockRows];
  std::vector<double> row(RowMemo::kCells), last(RowMemo::kCells, 0.0);
  std::string block_text;
  std::size_t next = 0, rows = 0, k = 0;
  const std::size_t n =
      5;  // the blocks' width (rows of other widths go through FormatCellsTo only)
  while (next + RowMemo::kCells <= values.size()) {
    const std::size_t width = 1 + k % RowMemo::kCells;
    std::string expected, decimal_expected;
    for (std::size_t i = 0; i < width; ++i) {
      row[i] = (k * 7 + i) % 5 == 0 ? last[i] : values[next++];
      const std::string text = std::isnan(row[i]) ? "nan" : StdToChars(row[i]);
      expected += (i ? "," : "") + text;
      decimal_expected += "," + (std::isnan(row[i]) ? std::string() : text);
    }
    ASSERT_EQ(std::string(out.data(), FormatCellsTo(out.data(), row.data(), width, memo)),
              expected);
    ASSERT_EQ(std::string(out.data(),
                          FormatDecimalCellsTo(out.data(), row.data(), width, decimal_memo, 0)),
              decimal_expected);
    if (width == n) {
      for (std::size_t j = 0; j < n; ++j) block[j * RowMemo::kBlockRows + rows] = row[j];
      block_text += expected + "\n";
      if (++rows == RowMemo::kBlockRows) {
        ASSERT_EQ(std::string(out.data(), FormatRowBlockTo(out.data(), block, rows, n, block_memo)),
                  block_text);
        rows = 0;
        block_text.clear();
      }
    }
    for (std::size_t i = 0; i < width; ++i) last[i] = row[i];
    ++k;
  }
  EXPECT_GT(k, std::size_t{180000} / twistfit_test::kCaseScale);
}

}  // namespace
}  // namespace twistfit_portable
