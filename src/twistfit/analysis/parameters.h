// twistfit/analysis/parameters.h — the fit's four base parameters by name, for option parsers
// (`fit --fix NAME=V`, a batch manifest's `bounds` cell).
//
// Contract: names are "mu" (dimensionless), "G" (pressure, Pa), "eta" (viscosity, Pa.s) and "a"
// (length, m); any other name is a UsageError listing them.
#pragma once

#include <string>

#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/common/units.h"

namespace twistfit::analysis {

Dimension ParameterDimension(const std::string& name);
ParameterSetting& ParameterSettingOf(TorsionFitOptions& o, const std::string& name);

}  // namespace twistfit::analysis
