// Number printing (common/format.h): FormatHuman gives 6 significant digits and a short exponent
// for messages; FormatDouble keeps the shortest round-trip form for machine output. The expected
// strings are the ones issue 9 asked for (decimal rounding of the given doubles, by hand).
// FormatDoubleTo (the in-place form behind predict and convert) must be the same characters as
// FormatDouble and parse back to the same bits, for random bit patterns of every exponent; and
// BlockWriter (format_writer.h) must write exactly what was put, across many blocks, and leave no
// file when it is not committed.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <unistd.h>

#include "twistfit/common/format.h"
#include "twistfit/common/format_writer.h"

namespace twistfit {
namespace {

TEST(FormatHuman, SixSignificantDigitsAndAShortExponent) {
  EXPECT_EQ(FormatHuman(4.9999999999999996e-06), "5e-6");  // 5 um as read from "5um"
  EXPECT_EQ(FormatHuman(999999999.9999993), "1e9");
  EXPECT_EQ(FormatHuman(0.0010000000000000002), "0.001");
  EXPECT_EQ(FormatHuman(1e-05), "1e-5");
  EXPECT_EQ(FormatHuman(0.2), "0.2");
  EXPECT_EQ(FormatHuman(3.42e6), "3.42e6");
  EXPECT_EQ(FormatHuman(6658), "6658");
  EXPECT_EQ(FormatHuman(123456.7), "123457");
  EXPECT_EQ(FormatHuman(1234567.0), "1.23457e6");
  EXPECT_EQ(FormatHuman(-0.000123456789), "-0.000123457");
  EXPECT_EQ(FormatHuman(1e-300), "1e-300");
  EXPECT_EQ(FormatHuman(1.5e100), "1.5e100");
  EXPECT_EQ(FormatHuman(0), "0");
  EXPECT_EQ(FormatHuman(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatHuman(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(FormatDouble, StaysRoundTrip) {
  for (const double v : {4.9999999999999996e-06, 999999999.9999993, 0.0010000000000000002, 0.1 + 0.2}) {
    const std::string s = FormatDouble(v);
    double back = 0;
    std::from_chars(s.data(), s.data() + s.size(), back);
    EXPECT_EQ(back, v) << s;
  }
  EXPECT_EQ(FormatDouble(0.0010000000000000002), "0.0010000000000000002");
}

TEST(FormatDoubleTo, SameTextAsFormatDoubleAndRoundTripsEveryBitPattern) {
  std::mt19937_64 rng(20261215);
  int checked = 0;
  for (int k = 0; k < 200000; ++k) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    char buf[kFormatDoubleChars];
    const std::string s(buf, FormatDoubleTo(buf, v));
    ASSERT_EQ(s, FormatDouble(v));
    if (!std::isfinite(v)) continue;
    double back = 0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), back);
    ASSERT_TRUE(res.ec == std::errc() && res.ptr == s.data() + s.size()) << s;
    ASSERT_EQ(std::memcmp(&back, &v, sizeof v), 0) << s;
    ++checked;
  }
  EXPECT_GT(checked, 199000);
  char buf[kFormatDoubleChars];
  EXPECT_EQ(std::string(buf, FormatDoubleTo(buf, -std::numeric_limits<double>::infinity())), "-inf");
  EXPECT_EQ(std::string(buf, FormatDoubleTo(buf, std::numeric_limits<double>::quiet_NaN())), "nan");
  EXPECT_EQ(std::string(buf, FormatDoubleTo(buf, -2.2250738585072014e-308)), "-2.2250738585072014e-308");
}

std::string Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Equality of two long texts, reported by the first difference (gtest's diff of 1 MB strings
// takes minutes).
::testing::AssertionResult SameText(const std::string& got, const std::string& want) {
  if (got == want) return ::testing::AssertionSuccess();
  std::size_t i = 0;
  while (i < got.size() && i < want.size() && got[i] == want[i]) ++i;
  return ::testing::AssertionFailure() << "sizes " << got.size() << " and " << want.size() << ", first difference at byte "
                                       << i << ": \"" << got.substr(i, 20) << "\" instead of \"" << want.substr(i, 20) << "\"";
}

TEST(BlockWriter, WritesExactlyWhatWasPutAcrossBlocks) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("twistfit_blockwriter_" + std::to_string(::getpid()) + ".csv")).string();
  std::string expected;
  {
    BlockWriter w(path);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1e6, 1e6);
    const std::string long_text(1000, 'x');  // longer than the writer's slack: written past the buffer
    for (int i = 0; i < 50000; ++i) {  // ~1 MB: many 64 KiB blocks
      const double v = u(rng);
      w.PutDouble(v);
      w.Put(',');
      w.Put(i % 1000 == 0 ? std::string_view(long_text) : std::string_view("ab"));
      w.Put('\n');
      expected += FormatDouble(v) + "," + (i % 1000 == 0 ? long_text : "ab") + "\n";
    }
    w.Commit();
  }
  EXPECT_TRUE(SameText(Slurp(path), expected));
  {
    BlockWriter w(path);  // not committed (an error mid-way): the old file stays, whole
    for (int i = 0; i < 100000; ++i) w.PutDouble(i);
  }
  EXPECT_TRUE(SameText(Slurp(path), expected));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace twistfit
