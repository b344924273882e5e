#include "twistfit/common/units.h"

#include <charconv>
#include <cmath>
#include <numbers>

#include "twistfit/common/error.h"

namespace twistfit {
namespace {

struct UnitEntry {
  std::string_view name;
  Dimension dim;
  double scale;
};

constexpr double kRpm = 2.0 * std::numbers::pi / 60.0;
constexpr double kDeg = std::numbers::pi / 180.0;

// Normalised spellings only (see NormalizeUnit). The first entry per dimension is SI.
constexpr UnitEntry kUnits[] = {
    {"m", Dimension::kLength, 1.0},
    {"mm", Dimension::kLength, 1e-3},
    {"um", Dimension::kLength, 1e-6},
    {"cm", Dimension::kLength, 1e-2},
    {"N", Dimension::kForce, 1.0},
    {"mN", Dimension::kForce, 1e-3},
    {"kN", Dimension::kForce, 1e3},
    {"Pa", Dimension::kPressure, 1.0},
    {"kPa", Dimension::kPressure, 1e3},
    {"MPa", Dimension::kPressure, 1e6},
    {"GPa", Dimension::kPressure, 1e9},
    {"Pa.s", Dimension::kViscosity, 1.0},
    {"Pas", Dimension::kViscosity, 1.0},
    {"mPa.s", Dimension::kViscosity, 1e-3},
    {"kPa.s", Dimension::kViscosity, 1e3},
    {"MPa.s", Dimension::kViscosity, 1e6},
    {"N.m", Dimension::kTorque, 1.0},
    {"Nm", Dimension::kTorque, 1.0},
    {"mN.m", Dimension::kTorque, 1e-3},
    {"mNm", Dimension::kTorque, 1e-3},
    {"uN.m", Dimension::kTorque, 1e-6},
    {"uNm", Dimension::kTorque, 1e-6},
    {"nN.m", Dimension::kTorque, 1e-9},
    {"nNm", Dimension::kTorque, 1e-9},
    {"g.cm", Dimension::kTorque, 9.80665e-5},  // gram-force centimetre (TRIOS LIMS)
    {"gf.cm", Dimension::kTorque, 9.80665e-5},
    {"rad", Dimension::kAngle, 1.0},
    {"mrad", Dimension::kAngle, 1e-3},
    {"urad", Dimension::kAngle, 1e-6},
    {"deg", Dimension::kAngle, kDeg},
    {"rad/s", Dimension::kAngularVelocity, 1.0},
    {"rad.s-1", Dimension::kAngularVelocity, 1.0},
    {"mrad/s", Dimension::kAngularVelocity, 1e-3},
    {"deg/s", Dimension::kAngularVelocity, kDeg},
    {"rpm", Dimension::kAngularVelocity, kRpm},
    {"1/min", Dimension::kAngularVelocity, kRpm},
    {"min-1", Dimension::kAngularVelocity, kRpm},
    {"s", Dimension::kTime, 1.0},
    {"ms", Dimension::kTime, 1e-3},
    {"min", Dimension::kTime, 60.0},
    {"h", Dimension::kTime, 3600.0},
    {"1", Dimension::kDimensionless, 1.0},
};

void ReplaceAll(std::string& s, std::string_view from, std::string_view to) {
  for (std::size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size())
    s.replace(pos, from.size(), to);
}

}  // namespace

std::string_view SiUnitName(Dimension d) {
  for (const auto& u : kUnits)
    if (u.dim == d) return u.name;
  return "1";
}

std::string NormalizeUnit(std::string_view unit) {
  std::string s(unit);
  auto trim = [](std::string& t) {
    const auto b = t.find_first_not_of(" \t");
    const auto e = t.find_last_not_of(" \t");
    t = b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
  };
  trim(s);
  if (s.size() >= 2 && ((s.front() == '[' && s.back() == ']') || (s.front() == '(' && s.back() == ')')))
    s = s.substr(1, s.size() - 2);
  trim(s);
  ReplaceAll(s, "\xC2\xB5", "u");  // U+00B5 micro sign
  ReplaceAll(s, "\xCE\xBC", "u");  // U+03BC Greek mu
  ReplaceAll(s, "\xC2\xB7", ".");  // U+00B7 middle dot
  ReplaceAll(s, "\xC3\x97", ".");  // U+00D7 multiplication sign
  ReplaceAll(s, "\xE2\x8B\x85", ".");  // U+22C5 dot operator
  ReplaceAll(s, "\xC2\xB0", "deg");    // U+00B0 degree sign
  ReplaceAll(s, "*", ".");
  ReplaceAll(s, " ", ".");
  ReplaceAll(s, "\xC2\xB7", ".");
  ReplaceAll(s, "degrees", "deg");
  ReplaceAll(s, "degree", "deg");
  ReplaceAll(s, "sec", "s");
  return s;
}

std::optional<double> UnitScale(std::string_view unit, Dimension d, bool empty_is_si) {
  const std::string n = NormalizeUnit(unit);
  if (n.empty()) {
    if (empty_is_si || d == Dimension::kDimensionless) return 1.0;
    return std::nullopt;
  }
  for (const auto& u : kUnits)
    if (u.dim == d && u.name == n) return u.scale;
  return std::nullopt;
}

std::string AcceptedUnits(Dimension d) {
  std::string out;
  for (const auto& u : kUnits) {
    if (u.dim != d) continue;
    if (!out.empty()) out += ", ";
    out += u.name;
  }
  return out;
}

double ParseQuantity(std::string_view text, Dimension d, std::string_view option_name) {
  std::string_view t = text;
  while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double v = 0;
  const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
  const std::string opt = "--" + std::string(option_name);
  if (res.ec != std::errc()) {
    throw UsageError(opt + ": expected a number with an optional unit, found \"" +
                     std::string(text) + "\"");
  }
  const std::string_view unit(res.ptr, static_cast<std::size_t>(t.data() + t.size() - res.ptr));
  const auto scale = UnitScale(unit, d, /*empty_is_si=*/true);
  if (!scale) {
    throw UsageError(opt + ": unknown unit \"" + std::string(unit) + "\" in \"" +
                     std::string(text) + "\"; accepted: " + AcceptedUnits(d) + " (or a bare SI number)");
  }
  const double si = v * *scale;
  if (!std::isfinite(si)) throw UsageError(opt + ": value is not finite: \"" + std::string(text) + "\"");
  return si;
}

}  // namespace twistfit
