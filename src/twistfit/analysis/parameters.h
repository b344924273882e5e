// twistfit/analysis/parameters.h — the fit's four base parameters, in one table: every place that
// names, parses, bounds, prints or scales them (the fit, its options, the table, the JSON options,
// the plot caption, a batch manifest's cells) reads it here.
//
// Contract: kParameters lists mu, G, eta, a in the engine's order (Layout::index[k], k = the
// enumerator's value):
//   name  dimension      SI unit  default bounds (SI)   report unit (plot caption)
//   mu    dimensionless  -        [1e-3, 5]             (none)
//   G     pressure       Pa       [1e2, 1e11]           MPa
//   eta   viscosity      Pa.s     [1e-6, 1e9]           Pa.s
//   a     length         m        [1e-5, 0.2]           mm
// eta's bounds are the log scale's: eta >= 0 physically, its lower bound is the stand-in for 0.
// Each is shared by the tests of a joint fit unless listed in TorsionFitOptions::per_test
// (`--shared` names the shared ones): then one per test, named NAME_K (K from 1). Under Hertz a is
// not a parameter (torsion_fit.h). The nuisance parameters torque0 and torque_offset [N.m] are
// always per test and are not in the table.
// FindParameter(name) is the exact name ("mu_2" is not a base name); BaseName("mu_2") = "mu" the
// base of an engine name (the text before the first '_': "torque_offset_2" -> "torque"), and
// BaseParameterOf("mu_2") its table entry. ParameterDimension / ParameterSettingOf throw UsageError for a name that
// is not in the table, listing the names.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/common/units.h"

namespace twistfit::analysis {

enum class BaseParameter { kMu = 0, kG = 1, kEta = 2, kA = 3 };

struct ParameterInfo {
  BaseParameter id;
  std::string_view name;
  Dimension dimension;
  std::string_view unit;  // SI, as the table prints it ("" for dimensionless)
  Bounds bounds;          // the physical defaults
  double report_factor;   // SI value * report_factor = the value in report_unit
  std::string_view report_unit;
};

inline constexpr std::array<ParameterInfo, 4> kParameters = {{
    {BaseParameter::kMu, "mu", Dimension::kDimensionless, "", {1e-3, 5}, 1, ""},
    {BaseParameter::kG, "G", Dimension::kPressure, "Pa", {1e2, 1e11}, 1e-6, "MPa"},
    {BaseParameter::kEta, "eta", Dimension::kViscosity, "Pa.s", {1e-6, 1e9}, 1, "Pa.s"},
    {BaseParameter::kA, "a", Dimension::kLength, "m", {1e-5, 0.2}, 1e3, "mm"},
}};

constexpr const ParameterInfo& Parameter(BaseParameter p) { return kParameters[static_cast<std::size_t>(p)]; }
// The entry named exactly `name`; nullptr for any other name.
const ParameterInfo* FindParameter(std::string_view name);
// The entry of an engine parameter name: "G" or "G_2" -> G; nullptr for torque0, torque_offset_1, ...
constexpr std::string_view BaseName(std::string_view engine_name) { return engine_name.substr(0, engine_name.find('_')); }
const ParameterInfo* BaseParameterOf(std::string_view engine_name);

Dimension ParameterDimension(const std::string& name);
ParameterSetting& ParameterSettingOf(TorsionFitOptions& o, const std::string& name);
ParameterSetting& SettingOf(TorsionFitOptions& o, BaseParameter p);
const ParameterSetting& SettingOf(const TorsionFitOptions& o, BaseParameter p);

}  // namespace twistfit::analysis
