// Protects common/units.cc: the SI scale of every unit spelling the tool accepts, each checked
// against its definition written out here (SI brochure, 9th ed.: prefixes; 1 rpm = 2 pi rad per
// 60 s; 1 deg = pi/180 rad; 1 gf = 9.80665e-3 N, the standard gravity of the CGPM 1901), not
// against numbers copied from units.cc. A row added to the product without a row here fails
// EveryAcceptedUnitIsTested, so the table cannot grow untested again (the review's surviving
// mutation: mrad/s 1e-3 -> 1e-2 passed because that row had no test).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "twistfit/common/error.h"
#include "twistfit/common/units.h"

namespace twistfit {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Prefixes and non-SI units from their definitions.
constexpr double kMilli = 1.0 / 1000, kMicro = kMilli / 1000, kNano = kMicro / 1000;
constexpr double kCenti = 1.0 / 100, kKilo = 1000, kMega = kKilo * 1000, kGiga = kMega * 1000;
constexpr double kMinute = 60, kHour = 60 * kMinute;
constexpr double kDegree = kPi / 180;
constexpr double kRevolutionPerMinute = 2 * kPi / kMinute;
constexpr double kGramForce = 1e-3 * 9.80665;  // N: 1 g times standard gravity

struct Row {
  const char* unit;
  Dimension dim;
  double si;  // 1 unit in SI
};

const std::vector<Row>& Definitions() {
  static const std::vector<Row> rows = {
      {"m", Dimension::kLength, 1},
      {"mm", Dimension::kLength, kMilli},
      {"um", Dimension::kLength, kMicro},
      {"cm", Dimension::kLength, kCenti},
      {"N", Dimension::kForce, 1},
      {"mN", Dimension::kForce, kMilli},
      {"kN", Dimension::kForce, kKilo},
      {"Pa", Dimension::kPressure, 1},
      {"kPa", Dimension::kPressure, kKilo},
      {"MPa", Dimension::kPressure, kMega},
      {"GPa", Dimension::kPressure, kGiga},
      {"Pa.s", Dimension::kViscosity, 1},
      {"Pas", Dimension::kViscosity, 1},
      {"mPa.s", Dimension::kViscosity, kMilli},
      {"kPa.s", Dimension::kViscosity, kKilo},
      {"MPa.s", Dimension::kViscosity, kMega},
      {"N.m", Dimension::kTorque, 1},
      {"Nm", Dimension::kTorque, 1},
      {"mN.m", Dimension::kTorque, kMilli},
      {"mNm", Dimension::kTorque, kMilli},
      {"uN.m", Dimension::kTorque, kMicro},
      {"uNm", Dimension::kTorque, kMicro},
      {"nN.m", Dimension::kTorque, kNano},
      {"nNm", Dimension::kTorque, kNano},
      {"g.cm", Dimension::kTorque, kGramForce * kCenti},
      {"gf.cm", Dimension::kTorque, kGramForce * kCenti},
      {"rad", Dimension::kAngle, 1},
      {"mrad", Dimension::kAngle, kMilli},
      {"urad", Dimension::kAngle, kMicro},
      {"deg", Dimension::kAngle, kDegree},
      {"rad/s", Dimension::kAngularVelocity, 1},
      {"rad.s-1", Dimension::kAngularVelocity, 1},
      {"mrad/s", Dimension::kAngularVelocity, kMilli},
      {"deg/s", Dimension::kAngularVelocity, kDegree},
      {"rpm", Dimension::kAngularVelocity, kRevolutionPerMinute},
      {"1/min", Dimension::kAngularVelocity, kRevolutionPerMinute},
      {"min-1", Dimension::kAngularVelocity, kRevolutionPerMinute},
      {"s", Dimension::kTime, 1},
      {"ms", Dimension::kTime, kMilli},
      {"min", Dimension::kTime, kMinute},
      {"h", Dimension::kTime, kHour},
      {"1", Dimension::kDimensionless, 1},
  };
  return rows;
}

const Dimension kAll[] = {Dimension::kDimensionless, Dimension::kLength,   Dimension::kForce,
                          Dimension::kPressure,      Dimension::kViscosity, Dimension::kTorque,
                          Dimension::kAngle,         Dimension::kAngularVelocity, Dimension::kTime};

// Relative agreement to a few ulps: the product may compute a scale in another order.
void ExpectScale(double got, double want, const std::string& what) {
  EXPECT_NEAR(got, want, 4e-16 * want) << what;
}

TEST(Units, EveryRowMatchesItsDefinition) {
  for (const Row& r : Definitions()) {
    const auto s = UnitScale(r.unit, r.dim);
    ASSERT_TRUE(s.has_value()) << r.unit;
    ExpectScale(*s, r.si, r.unit);
    // The same through the command-line parser: "2.5 UNIT" (a space, so "1/min" stays whole).
    if (r.dim != Dimension::kDimensionless)
      ExpectScale(ParseQuantity(std::string("2.5 ") + r.unit, r.dim, "x"), 2.5 * r.si, r.unit);
  }
}

TEST(Units, EveryAcceptedUnitIsTested) {
  std::map<Dimension, std::set<std::string>> tested;
  for (const Row& r : Definitions()) tested[r.dim].insert(r.unit);
  for (Dimension d : kAll) {
    std::set<std::string> accepted;
    const std::string list = AcceptedUnits(d);
    for (std::size_t pos = 0; pos <= list.size();) {
      const std::size_t end = std::min(list.find(", ", pos), list.size());
      accepted.insert(list.substr(pos, end - pos));
      pos = end + 2;
    }
    EXPECT_EQ(accepted, tested[d]) << "AcceptedUnits(" << static_cast<int>(d) << ") = " << list;
  }
}

TEST(Units, SiNameIsTheUnitOfScaleOne) {
  const std::map<Dimension, std::string> si = {
      {Dimension::kDimensionless, "1"}, {Dimension::kLength, "m"},      {Dimension::kForce, "N"},
      {Dimension::kPressure, "Pa"},     {Dimension::kViscosity, "Pa.s"}, {Dimension::kTorque, "N.m"},
      {Dimension::kAngle, "rad"},       {Dimension::kAngularVelocity, "rad/s"},
      {Dimension::kTime, "s"}};
  for (Dimension d : kAll) {
    EXPECT_EQ(SiUnitName(d), si.at(d));
    EXPECT_EQ(UnitScale(SiUnitName(d), d), 1.0);
  }
}

TEST(Units, UnknownOrWrongDimensionIsNeverScaleOne) {
  EXPECT_FALSE(UnitScale("MN", Dimension::kForce));    // case-sensitive: mN is not MN
  EXPECT_FALSE(UnitScale("mm", Dimension::kTorque));   // a length is not a torque
  EXPECT_FALSE(UnitScale("", Dimension::kLength));     // empty is SI only when asked
  EXPECT_EQ(UnitScale("", Dimension::kLength, true), 1.0);
  EXPECT_THROW(ParseQuantity("5 furlongs", Dimension::kLength, "a"), UsageError);
}

}  // namespace
}  // namespace twistfit
