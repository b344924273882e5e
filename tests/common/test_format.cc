// Number printing (common/format.h): FormatHuman gives 6 significant digits and a short exponent
// for messages; FormatDouble keeps the shortest round-trip form for machine output. The expected
// strings are the ones issue 9 asked for (decimal rounding of the given doubles, by hand).
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <limits>

#include "twistfit/common/format.h"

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

}  // namespace
}  // namespace twistfit
