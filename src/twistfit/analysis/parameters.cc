#include "twistfit/analysis/parameters.h"

#include "twistfit/common/error.h"

namespace twistfit::analysis {
namespace {

const ParameterInfo& Known(const std::string& name) {
  if (const ParameterInfo* p = FindParameter(name)) return *p;
  std::string list;
  for (std::size_t k = 0; k < kParameters.size(); ++k)
    list += std::string(k == 0 ? "" : k + 1 == kParameters.size() ? " or " : ", ") + std::string(kParameters[k].name);
  throw UsageError("unknown parameter \"" + name + "\"; expected " + list);
}

}  // namespace

const ParameterInfo* FindParameter(std::string_view name) {
  for (const auto& p : kParameters)
    if (p.name == name) return &p;
  return nullptr;
}

const ParameterInfo* BaseParameterOf(std::string_view engine_name) {
  return FindParameter(BaseName(engine_name));
}

Bounds DefaultBounds(const std::string& name) {
  const ParameterInfo* p = FindParameter(name);
  return p ? p->bounds : Parameter(BaseParameter::kA).bounds;  // (the old fallback: a's)
}

Dimension ParameterDimension(const std::string& name) { return Known(name).dimension; }

ParameterSetting& SettingOf(TorsionFitOptions& o, BaseParameter p) {
  switch (p) {
    case BaseParameter::kMu: return o.mu;
    case BaseParameter::kG: return o.G;
    case BaseParameter::kEta: return o.eta;
    default: return o.a;
  }
}

const ParameterSetting& SettingOf(const TorsionFitOptions& o, BaseParameter p) {
  return SettingOf(const_cast<TorsionFitOptions&>(o), p);
}

ParameterSetting& ParameterSettingOf(TorsionFitOptions& o, const std::string& name) { return SettingOf(o, Known(name).id); }

}  // namespace twistfit::analysis
