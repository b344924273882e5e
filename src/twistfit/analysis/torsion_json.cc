// The `fit` JSON report (../shared/docs/cli.md). Never NaN: an absent quantity is an absent key.
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "twistfit/analysis/parameters.h"
#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/fit/fit_json.h"

namespace twistfit::analysis {
namespace {

using Json = nlohmann::ordered_json;

void PutIfFinite(Json& j, const char* key, double v) {
  if (std::isfinite(v)) j[key] = v;
}

// The interval key names its level (../shared/docs/cli.md): ci95, ci90, ci99.9.
std::string CiKey(double level) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "ci%.10g", std::round(level * 1e6) / 1e4);
  return buf;
}

Json Derived(const DerivedQuantity& q, const char* method, const std::string& key) {
  Json j;
  PutIfFinite(j, "value", q.value);
  if (q.standard_error) j["stderr"] = *q.standard_error;
  if (q.ci) {
    j[key] = {q.ci->lower, q.ci->upper};
    if (q.ci->one_sided) j["ci_one_sided"] = true;
    j["ci_method"] = method;
  }
  if (!q.note.empty()) j["note"] = q.note;
  return j;
}

}  // namespace

Json ToJson(const TorsionFitResult& r, const std::vector<std::string>& files) {
  const fit::FitResult& c = r.core;
  Json j;
  j["schema"] = "twistfit.fit/1";
  j["files"] = files;
  j["n"] = c.n;
  j["dof"] = c.dof;
  j["model"] = {{"name", r.model_name}, {"evaluator", model::EvaluatorName(r.evaluator)}, {"reason", r.model_reason}};
  j["status"] = ToString(r.status);
  j["level"] = c.confidence_level;
  const std::string key = CiKey(c.confidence_level);
  j["warnings"] = r.warnings;
  Json params = Json::object();
  const bool not_id = r.a_reference.has_value();
  for (const auto& p : c.parameters) {
    Json q;
    // Not determined (torsion_fit.h): no interval, the reason; a dropped term has no value.
    if (const auto* nd = r.FindNotDetermined(p.name)) {
      if (nd->has_value) PutIfFinite(q, "value", p.value);
      q["status"] = "not_determined";
      q["reason"] = nd->reason;
      params[p.name] = std::move(q);
      continue;
    }
    PutIfFinite(q, "value", p.value);
    const bool base_not_id = not_id && FindParameter(p.name) != nullptr;  // the exact name: mu_1 is not
    if (!base_not_id) {
      if (p.standard_error) q["stderr"] = *p.standard_error;
      if (p.ci) {
        q[key] = {p.ci->lower, p.ci->upper};
        if (p.ci->one_sided) q["ci_one_sided"] = true;
      }
    }
    q["ci_method"] = fit::ToString(p.ci_method);
    q["status"] = fit::ToString(p.status);
    if (base_not_id) {
      q["identifiable"] = false;
      for (const auto& rg : r.ranges)
        if (rg.name == p.name) q["range_over_a_bounds"] = {rg.lo, rg.hi};
      if (p.name == "a") q["note"] = "held at the reference radius: a cannot be fitted from one torque-twist curve";
      else q["note"] = "value at a = a_reference; not determined by the data";
    } else {
      for (const auto& rg : r.ranges)  // Hertz with E* from G (hertz_fit.h): the family's range
        if (rg.name == p.name) q["identifiable"] = false, q["range_along_null_direction"] = {rg.lo, rg.hi};
      if (!p.note.empty()) q["note"] = p.note;
    }
    params[p.name] = std::move(q);
  }
  if (!params.contains("a") && r.a_reference) params["a"] = {{"value", *r.a_reference}, {"status", "fixed"}};
  if (!params.contains("a") && r.hertz_a) {  // a from Hertz with E* given (hertz_fit.h)
    params["a"] = Derived(*r.hertz_a, "delta", key);
    params["a"]["status"] = "derived";
  }
  j["parameters"] = std::move(params);
  if (r.a_reference) j["a_reference_m"] = *r.a_reference;
  const char* method = "delta";
  j["derived"] = {{"torque_max_Nm", Derived(r.torque_max, method, key)},
                  {"stiffness0_Nm_per_rad", Derived(r.stiffness0, method, key)},
                  {"time_constant_s", Derived(r.time_constant, method, key)}};
  if (!r.derived_per_test.empty()) {  // a joint fit with per-test parameters: each test's own
    Json per = Json::array();
    for (const auto& d : r.derived_per_test)
      per.push_back({{"test", d.test + 1},
                     {"torque_max_Nm", Derived(d.torque_max, method, key)},
                     {"stiffness0_Nm_per_rad", Derived(d.stiffness0, method, key)},
                     {"time_constant_s", Derived(d.time_constant, method, key)}});
    j["derived"]["per_test"] = std::move(per);
  }
  j["sse"] = c.sse;
  j["sigma"] = c.sigma;
  if (c.r2) j["r2"] = *c.r2;
  if (c.aicc) j["aicc"] = *c.aicc;
  PutIfFinite(j, "bic", c.bic);
  // The engine's objects alone (fit_json.h), not the whole FitResult's JSON to pick three from.
  j["residuals"] = fit::ResidualsJson(c);
  j["identifiability"] = fit::IdentifiabilityJson(c);
  j["solver"] = fit::SolverJson(c);
  if (r.lack_of_fit.noise.sd > 0) {
    const LackOfFit& l = r.lack_of_fit;
    j["lack_of_fit"] = {{"noise_sd_Nm", l.noise.sd},         {"noise_lag1_correlation", l.noise.rho},
                        {"variance_ratio", l.ratio},         {"variance_ratio_limit", l.ratio_limit},
                        {"misfit", l.misfit},                {"f_signal", l.f_signal},
                        {"no_signal", l.no_signal}};
  }
  Json iv = {{"method", r.interval_method}};
  if (r.wald_check.ran)
    iv["wald_check"] = {{"min_rise", r.wald_check.min_rise}, {"parameter", r.wald_check.parameter},
                        {"limit", kMinWaldRise}, {"off", r.wald_check.off()}};
  j["intervals"] = std::move(iv);
  Json br = Json::array();
  for (const auto& b : r.branches)
    br.push_back({{"kind", ToString(b.kind)}, {"first_row", b.first}, {"last_row", b.last}, {"beta0_rad", b.beta0},
                  {"torque0_Nm", b.torque0}});
  j["branches"] = std::move(br);
  return j;
}

}  // namespace twistfit::analysis
