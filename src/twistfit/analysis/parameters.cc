#include "twistfit/analysis/parameters.h"

#include "twistfit/common/error.h"

namespace twistfit::analysis {

Dimension ParameterDimension(const std::string& name) {
  if (name == "mu") return Dimension::kDimensionless;
  if (name == "G") return Dimension::kPressure;
  if (name == "eta") return Dimension::kViscosity;
  if (name == "a") return Dimension::kLength;
  throw UsageError("unknown parameter \"" + name + "\"; expected mu, G, eta or a");
}

ParameterSetting& ParameterSettingOf(TorsionFitOptions& o, const std::string& name) {
  ParameterDimension(name);
  return name == "mu" ? o.mu : name == "G" ? o.G : name == "eta" ? o.eta : o.a;
}

}  // namespace twistfit::analysis
