#include "twistfit/fit/fit_json.h"

#include <cmath>

namespace twistfit::fit {
namespace {
// JSON has no NaN / inf: such a number becomes null (the contract avoids producing them).
template <class J>
J NumberAs(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}

template <class J>
J ToJsonImpl(const FitResult& r) {
  auto Number = [](double v) { return NumberAs<J>(v); };
  J j;
  j["status"] = ToString(r.status);
  j["message"] = r.message;
  j["warnings"] = r.warnings;
  j["n"] = r.n;
  j["p"] = r.p;
  j["dof"] = r.dof;
  J params = J::object();
  for (const ParameterResult& p : r.parameters) {
    J q;
    q["value"] = Number(p.value);
    if (p.standard_error) q["stderr"] = Number(*p.standard_error);
    if (p.ci) {
      q["ci95"] = J::array({Number(p.ci->lower), Number(p.ci->upper)});
      q["ci_one_sided"] = p.ci->one_sided;
    }
    q["ci_method"] = ToString(p.ci_method);
    q["status"] = ToString(p.status);
    if (p.bound != BoundSide::kNone) q["bound"] = ToString(p.bound);
    q["start"] = Number(p.start);
    if (p.bootstrap_sd) q["bootstrap_sd"] = Number(*p.bootstrap_sd);
    if (p.profile_failure) {
      J f;
      f["reason"] = p.profile_failure->reason;
      if (p.profile_failure->stopped_at) f["stopped_at"] = Number(*p.profile_failure->stopped_at);
      q["profile_failure"] = f;
    }
    if (!p.note.empty()) q["note"] = p.note;
    params[p.name] = q;
  }
  j["parameters"] = params;
  j["sse"] = Number(r.sse);
  j["s2"] = Number(r.s2);
  j["sigma"] = Number(r.sigma);
  if (r.r2) j["r2"] = Number(*r.r2);
  j["log_likelihood"] = Number(r.log_likelihood);
  if (r.aicc) j["aicc"] = Number(*r.aicc);
  j["bic"] = Number(r.bic);
  j["confidence_level"] = r.confidence_level;
  j["interval_dof"] = Number(r.interval_dof);
  j["t_quantile"] = Number(r.t_quantile);
  j["t_quantile_one_sided"] = Number(r.t_quantile_one_sided);
  const ResidualDiagnostics& d = r.residual_diagnostics;
  J res;
  res["durbin_watson"] = Number(d.durbin_watson);
  res["lag1_autocorrelation"] = Number(d.lag1_autocorrelation);
  res["autocorrelated"] = d.autocorrelated;
  res["effective_n"] = Number(d.effective_n);
  res["correction"] = ToString(d.correction);
  res["covariance_inflation"] = Number(d.covariance_inflation);
  if (d.block_length > 0) res["block_length"] = d.block_length;
  j["residuals"] = res;
  const Identifiability& id = r.identifiability;
  J idj;
  J sv = J::array();
  for (double v : id.singular_values) sv.push_back(Number(v));
  idj["singular_values"] = sv;
  idj["order"] = id.order;
  idj["condition_number"] = Number(id.condition_number);
  idj["rank"] = id.rank;
  J nds = J::array();
  for (const NullDirection& nd : id.null_directions) {
    J x;
    x["singular_value"] = Number(nd.singular_value);
    J comp = J::object();
    for (std::size_t k = 0; k < nd.names.size(); ++k) comp[nd.names[k]] = Number(nd.components[k]);
    x["parameters"] = comp;
    nds.push_back(x);
  }
  idj["null_directions"] = nds;
  j["identifiability"] = idj;
  if (!r.covariance.empty()) {
    const std::size_t p = r.parameters.size();
    J order = J::array();
    for (const auto& q : r.parameters) order.push_back(q.name);
    J m = J::array();
    for (std::size_t a = 0; a < p; ++a) {
      J row = J::array();
      for (std::size_t b = 0; b < p; ++b) row.push_back(Number(r.covariance[a * p + b]));
      m.push_back(row);
    }
    j["covariance"] = {{"order", order}, {"matrix", m}};
  }
  const SolverReport& s = r.solver;
  j["solver"] = {{"termination", s.termination},       {"message", s.message},
                 {"iterations", s.iterations},         {"starts", s.starts},
                 {"starts_agreeing", s.starts_agreeing}, {"prior_passes", s.prior_passes}, {"polish_steps", s.polish_steps},
                 {"householder_evaluations", s.householder_evaluations},
                 {"initial_objective", Number(s.initial_objective)},
                 {"gradient_max_norm", Number(s.gradient_max_norm)}};
  return j;
}
}  // namespace

nlohmann::json ToJson(const FitResult& r) { return ToJsonImpl<nlohmann::json>(r); }
nlohmann::ordered_json ToOrderedJson(const FitResult& r) {
  return ToJsonImpl<nlohmann::ordered_json>(r);
}

}  // namespace twistfit::fit
