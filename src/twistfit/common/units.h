// twistfit/common/units.h — physical units and quantities with units, to SI.
//
// Contract: a unit string is normalised before look-up (UTF-8 micro signs "µ"/"μ" -> "u";
// "·", "*", "×" and single spaces between factors -> "."; "°" -> "deg"; surrounding brackets
// "[..]"/"(..)" removed), then matched case-sensitively (mN is not MN) against a fixed table per
// dimension. The scale multiplies a value in that unit to give SI (N.m, rad, rad/s, N, s, m,
// Pa, Pa.s). Revolution-based angular velocities: 1 rpm = 1 1/min = 2 pi/60 rad/s.
// An unknown unit is never given a silent scale of 1: UnitScale returns nullopt and
// ParseQuantity throws UsageError listing the accepted units.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace twistfit {

enum class Dimension {
  kDimensionless,
  kLength,           // m
  kForce,            // N
  kPressure,         // Pa (moduli)
  kViscosity,        // Pa.s
  kTorque,           // N.m
  kAngle,            // rad
  kAngularVelocity,  // rad/s
  kTime,             // s
};

// The SI unit's display name ("N.m", "rad/s", ...); "1" for dimensionless.
std::string_view SiUnitName(Dimension d);

// Normalised spelling used for matching (see the contract above).
std::string NormalizeUnit(std::string_view unit);

// SI scale factor of `unit` for dimension `d`, or nullopt when the unit is not known for `d`.
// The empty unit is accepted only for kDimensionless (and, as SI, for every dimension when
// `empty_is_si` is true: a bare number on the command line is SI).
std::optional<double> UnitScale(std::string_view unit, Dimension d, bool empty_is_si = false);

// Accepted spellings for dimension `d`, for error messages: "N.m, mN.m, uN.m, ...".
std::string AcceptedUnits(Dimension d);

// "3.42MPa", "5 mm", "6658Pa.s", "0.1rad/s", "2deg", "15mN.m", "20.05" (SI) -> SI value.
// Throws UsageError("--NAME: ...") naming the option, the text and the accepted units.
double ParseQuantity(std::string_view text, Dimension d, std::string_view option_name);

}  // namespace twistfit
