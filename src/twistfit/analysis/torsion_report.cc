// The report's additions to the fit result (torsion_report.h).
#include "twistfit/analysis/torsion_report.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "twistfit/analysis/parameters.h"

namespace twistfit::analysis {
namespace {

using Json = nlohmann::ordered_json;

// {"source", "value"} when v is constant over rows first..last (finite values), else "range".
Json ChannelUse(const std::vector<double>& v, std::size_t first, std::size_t last, const std::string& source) {
  Json j;
  j["source"] = source;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = first; i <= last && i < v.size(); ++i)
    if (std::isfinite(v[i])) lo = std::min(lo, v[i]), hi = std::max(hi, v[i]);
  if (source == "none") j["value"] = 0.0;  // a static ramp: omega = 0 at every point
  else if (lo == hi) j["value"] = lo;
  else if (lo < hi) {
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = first; i <= last && i < v.size(); ++i)
      if (std::isfinite(v[i])) sum += v[i], ++n;
    j["range"] = {lo, hi};
    j["mean"] = sum / static_cast<double>(n);
  }
  return j;
}

const char* BootstrapResampling(fit::BootstrapKind k) {
  switch (k) {
    case fit::BootstrapKind::kResidual: return "residual";
    case fit::BootstrapKind::kBlock: return "block";
    case fit::BootstrapKind::kAuto: break;
  }
  return "auto";
}

}  // namespace

Correlation FreeParameterCorrelation(const fit::FitResult& r) {
  Correlation c;
  const std::size_t np = r.parameters.size();
  if (r.covariance.size() != np * np) return c;
  std::vector<std::size_t> keep;
  for (std::size_t j = 0; j < np; ++j) {
    const double v = r.covariance[j * np + j];
    if (v > 0 && std::isfinite(v)) keep.push_back(j);
  }
  for (const std::size_t j : keep) c.names.push_back(r.parameters[j].name);
  for (const std::size_t i : keep)
    for (const std::size_t j : keep)
      c.matrix.push_back(i == j ? 1.0
                                : r.covariance[i * np + j] / std::sqrt(r.covariance[i * np + i] * r.covariance[j * np + j]));
  return c;
}

Json OptionsJson(const TorsionFitOptions& o) {
  Json j;
  j["model"] = ToString(o.model);
  j["evaluator"] = o.evaluator ? model::EvaluatorName(*o.evaluator) : "auto";
  j["ci"] = fit::ToString(o.engine.interval_method);
  j["level"] = o.engine.confidence_level;
  j["bootstrap_replicates"] = o.engine.bootstrap_samples;
  j["bootstrap_resampling"] = BootstrapResampling(o.engine.bootstrap_kind);
  j["starts"] = o.engine.num_starts;
  j["seed"] = o.engine.seed;
  Json params;
  for (const ParameterInfo& info : kParameters) {
    const std::string name(info.name);
    const ParameterSetting* s = &SettingOf(o, info.id);
    Json p;
    if (s->fixed) {
      p["fixed"] = *s->fixed;
    } else {
      const Bounds d = info.bounds;
      p["lower"] = s->lower.value_or(std::string(name) == "a" && o.a_min ? *o.a_min : d.lower);
      p["upper"] = s->upper.value_or(std::string(name) == "a" && o.a_max ? *o.a_max : d.upper);
      if (s->start) p["start"] = *s->start;
    }
    params[name] = std::move(p);
  }
  j["parameters"] = std::move(params);
  if (o.a_prior_mean) {
    j["a_prior"]["mean"] = *o.a_prior_mean;
    if (o.a_prior_sd) j["a_prior"]["sd"] = *o.a_prior_sd;
  }
  if (o.a_min && o.a_max) j["a_bounds"] = {*o.a_min, *o.a_max};
  if (o.hertz) {
    j["hertz"]["R"] = o.hertz->R;
    if (o.hertz->Estar > 0) j["hertz"]["Estar"] = o.hertz->Estar;
    else j["hertz"]["nu"] = o.hertz->nu;
  }
  j["per_test"] = o.per_test;
  return j;
}

Json TestsJson(const std::vector<TorsionTest>& tests, const TorsionFitResult& r) {
  Json out = Json::array();
  for (std::size_t t = 0; t < tests.size(); ++t) {
    const TorsionTest& x = tests[t];
    Json j;
    j["file"] = x.file.empty() ? x.source : x.file;
    if (x.step_index > 0) j["step"] = {{"index", x.step_index}, {"name", x.step_name}};
    // The test's branches (several for a multi-cycle history): kinds "+"-joined, rows from the
    // first branch's first to the last branch's last.
    std::string kind;
    std::size_t first = 0, last = 0;
    bool any = false;
    for (const auto& b : r.branches) {
      if (static_cast<std::size_t>(b.test) != t) continue;
      kind += (any ? "+" : "") + std::string(ToString(b.kind));
      if (!any) first = b.first;
      last = b.last;
      any = true;
    }
    if (any && t < r.points_per_test.size()) {
      j["branch"] = kind;
      j["points_fitted"] = r.points_per_test[t];
      j["P_N"] = ChannelUse(x.P_N, first, last, x.P_source);
      j["omega_rad_s"] = ChannelUse(x.omega_rad_s, first, last, x.omega_source);
    }
    out.push_back(std::move(j));
  }
  return out;
}

Json ReportJson(const TorsionFitResult& r, const std::vector<std::string>& files, const std::vector<TorsionTest>& tests,
                const TorsionFitOptions& o, const std::string& version) {
  Json base = ToJson(r, files);
  Json j;
  for (auto&& item : base.items()) {  // moved, not copied: base is dropped after
    const std::string& key = item.key();
    j[key] = std::move(item.value());
    if (key == "schema") j["twistfit_version"] = version;
    if (key == "derived") {
      const Correlation c = FreeParameterCorrelation(r.core);
      if (!c.names.empty()) {
        Json m = Json::array();
        for (std::size_t i = 0; i < c.names.size(); ++i)
          m.push_back(std::vector<double>(c.matrix.begin() + i * c.names.size(), c.matrix.begin() + (i + 1) * c.names.size()));
        j["correlation"] = {{"parameters", c.names}, {"matrix", std::move(m)}};
      }
    }
  }
  for (const auto& p : r.core.parameters)
    if (p.ci_method == fit::IntervalKind::kBootstrapResidual || p.ci_method == fit::IntervalKind::kBootstrapBlock) {
      j["bootstrap"] = {{"replicates", o.engine.bootstrap_samples},
                        {"resampling", p.ci_method == fit::IntervalKind::kBootstrapBlock ? "block" : "residual"}};
      if (p.ci_method == fit::IntervalKind::kBootstrapBlock)
        j["bootstrap"]["block_length"] = r.core.residual_diagnostics.block_length;
      break;
    }
  j["options"] = OptionsJson(o);
  j["tests"] = TestsJson(tests, r);
  return j;
}

}  // namespace twistfit::analysis
