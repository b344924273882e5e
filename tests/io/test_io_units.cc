// The number parser (bad-input #21-#23) and the unit spellings of the issue, through a column.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>
#include <numbers>

#include "twistfit/io/number.h"
#include "twistfit/io/reader.h"

namespace twistfit::io {
namespace {

double Parse(std::string_view s, char dec = '.') {
  double v = -12345;
  EXPECT_EQ(ParseNumber(s, dec, &v), NumberStatus::kOk) << s;
  return v;
}

TEST(Number, SyntaxAcceptedLikeNistFiles) {
  EXPECT_EQ(Parse(".5"), 0.5);
  EXPECT_EQ(Parse("5."), 5.0);
  EXPECT_EQ(Parse("1E-0"), 1.0);
  EXPECT_EQ(Parse("1.5E+3"), 1500.0);
  EXPECT_EQ(Parse("+2.25"), 2.25);
  EXPECT_EQ(Parse("  -3 "), -3.0);
  EXPECT_EQ(Parse("9.06666682567447E-06"), 9.06666682567447E-06);
  EXPECT_EQ(Parse("4,75275E+003", ','), 4752.75);
  EXPECT_EQ(Parse("-0,09", ','), -0.09);
}

TEST(Number, MissingBadNonFiniteUnderflow) {
  double v = 7;
  for (std::string_view m : {"", " ", "NaN", "nan", "NA", "N/A", "n/a", "NULL", "null", "None", "--", "#N/A", "-1.#IND", "<NA>"})
    EXPECT_EQ(ParseNumber(m, '.', &v), NumberStatus::kMissing) << m;
  EXPECT_EQ(v, 7);  // never written: a missing cell is not 0
  for (std::string_view b : {"0xB6453", "abc", "1,5", "10/17/2022", "1.2.3", "1e", "FRT", "++1"})
    EXPECT_EQ(ParseNumber(b, '.', &v), NumberStatus::kBad) << b;
  EXPECT_EQ(ParseNumber("1.5", ',', &v), NumberStatus::kBad);
  for (std::string_view n : {"inf", "-Infinity", "INF", "1e999", "-1e400"})
    EXPECT_EQ(ParseNumber(n, '.', &v), NumberStatus::kNonFinite) << n;
  EXPECT_EQ(ParseNumber("1e-400", '.', &v), NumberStatus::kUnderflow);
  EXPECT_EQ(v, 0.0);
}

// ParseNumber's fast path (Clinger's, number.cc) must give the bits std::from_chars gives (the
// correctly rounded value, an independent implementation) on decimal cells of every shape:
// 1-25 digits, the point anywhere or absent, exponents e/E with sign or none, +-0, and the
// edges of the fast path (2^53, 10^22, 19 digits); cells outside it go to from_chars anyway.
TEST(Number, SameBitsAsFromCharsOnRandomDecimalCells) {
  std::mt19937_64 rng(20261215);
  std::vector<std::string> cells = {"9007199254740992", "9007199254740993", "9007199254740991e22", "1e22", "1e23",
                                    "1e-22", "1e-23", "1234567890123456789", "12345678901234567890", "0e9999",
                                    "-0", "-0.0e-5", "0.000000e+00", "32768.00", "1004.64", "-183.214", "5.",
                                    ".5", "4.9406564584124654e-324", "2.2250738585072014e-308"};
  for (int k = 0; k < 300000; ++k) {
    std::string c = rng() % 2 ? "-" : "";
    const int n = 1 + static_cast<int>(rng() % 25);
    const int point = static_cast<int>(rng() % (n + 2)) - 1;  // -1: none
    for (int i = 0; i < n; ++i) {
      if (i == point) c += '.';
      c += static_cast<char>('0' + (i == 0 && rng() % 4 ? 1 + rng() % 9 : rng() % 10));
    }
    if (point == n) c += '.';
    if (rng() % 2) {
      c += rng() % 2 ? 'e' : 'E';
      const int r = static_cast<int>(rng() % 3);
      if (r == 1) c += '+';
      if (r == 2) c += '-';
      c += std::to_string(rng() % (rng() % 2 ? 30 : 400));
    }
    cells.push_back(c);
  }
  int compared = 0;
  for (const std::string& c : cells) {
    double want = 0, got = 0;
    const auto r = std::from_chars(c.data(), c.data() + c.size(), want);
    if (r.ec != std::errc() || r.ptr != c.data() + c.size() || !std::isfinite(want)) continue;
    ASSERT_EQ(ParseNumber(c, '.', &got), NumberStatus::kOk) << c;
    ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << c << ": " << got << " instead of " << want;
    ++compared;
  }
  EXPECT_GT(compared, 250000);
  // The bytes next to the digits ('/' = '0' - 1, ':' = '9' + 1), a NUL and bytes >= 0x80 put in
  // anywhere after the first byte: never a digit to the 8-byte scan, so never a number.
  int rejected = 0;
  double v_bad = 0;
  for (std::size_t k = 20; k < cells.size(); k += 7) {
    std::string c = cells[k];
    if (c.size() < 2) continue;
    const char bad[] = {'/', ':', '\0', '\x80', '\xB0', '\xFF'};
    c[1 + rng() % (c.size() - 1)] = bad[rng() % sizeof bad];
    ASSERT_EQ(ParseNumber(c, '.', &v_bad), NumberStatus::kBad) << c;
    ++rejected;
  }
  EXPECT_GT(rejected, 40000);
  // Exponents too long for the fast path (whose digits must not overflow it) go the full route.
  double v = 0;
  EXPECT_EQ(ParseNumber("1e99999999999999999999", '.', &v), NumberStatus::kNonFinite);
  EXPECT_EQ(ParseNumber("1e-99999999999999999999", '.', &v), NumberStatus::kUnderflow);
  EXPECT_EQ(ParseNumber("1e00000000000000000001", '.', &v), NumberStatus::kOk);
  EXPECT_EQ(v, 10.0);
}

struct UnitCase {
  const char* header;
  const char* unit;
  double value_si;  // of the cell "2"
};

TEST(Units, IssueTableThroughColumns) {
  const double pi = std::numbers::pi;
  const UnitCase cases[] = {
      {"Torque", "N.m", 2},         {"Torque", "mN.m", 2e-3},    {"Torque", "uN.m", 2e-6},
      {"Torque", "\xC2\xB5N.m", 2e-6}, {"Torque", "nN.m", 2e-9}, {"Torque", "g.cm", 2 * 9.80665e-5},
      {"Torque", "N m", 2},         {"Torque", "\xC2\xB5Nm", 2e-6},
      {"Angle", "rad", 2},          {"Angle", "mrad", 2e-3},     {"Angle", "\xC2\xB5rad", 2e-6},
      {"Angle", "deg", 2 * pi / 180}, {"Angle", "\xC2\xB0", 2 * pi / 180},
      {"Velocity", "rad/s", 2},     {"Velocity", "1/min", 2 * 2 * pi / 60}, {"Velocity", "rpm", 2 * 2 * pi / 60},
      {"Velocity", "deg/s", 2 * pi / 180},
      {"Normal force", "N", 2},     {"Normal force", "mN", 2e-3}, {"Normal force", "kN", 2e3},
      {"Time", "s", 2},             {"Time", "ms", 2e-3},        {"Time", "min", 120},  {"Time", "h", 7200},
  };
  for (const auto& c : cases) {
    const std::string csv = std::string("x,") + c.header + " [" + c.unit + "]\n1,2\n";
    const Dataset ds = ReadBuffer(csv, "u.csv");
    const Step& s = ds.steps.at(0);
    const std::vector<double>* ch = nullptr;
    const std::string h = c.header;
    if (h == "Torque") ch = &s.torque_Nm;
    if (h == "Angle") ch = &s.angle_rad;
    if (h == "Velocity") ch = &s.angular_velocity_rad_s;
    if (h == "Normal force") ch = &s.normal_force_N;
    if (h == "Time") ch = &s.time_s;
    ASSERT_EQ(ch->size(), 1u) << csv;
    EXPECT_DOUBLE_EQ((*ch)[0], c.value_si) << csv;
  }
}

}  // namespace
}  // namespace twistfit::io
