#include "twistfit/fit/fit_json.h"

#include <cmath>
#include <utility>

namespace twistfit::fit {
namespace {
// JSON has no NaN / inf: such a number becomes null (the contract avoids producing them).
template <class J>
J NumberAs(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}

// The residual diagnostics, identifiability and solver objects (also alone: SolverJson & c.).
template <class J>
J ResidualsImpl(const ResidualDiagnostics& d) {
  J res;
  res["durbin_watson"] = NumberAs<J>(d.durbin_watson);
  res["lag1_autocorrelation"] = NumberAs<J>(d.lag1_autocorrelation);
  res["autocorrelated"] = d.autocorrelated;
  res["effective_n"] = NumberAs<J>(d.effective_n);
  res["correction"] = ToString(d.correction);
  res["covariance_inflation"] = NumberAs<J>(d.covariance_inflation);
  if (d.block_length > 0) res["block_length"] = d.block_length;
  return res;
}

template <class J>
J IdentifiabilityImpl(const Identifiability& id) {
  J idj;
  J sv = J::array();
  for (double v : id.singular_values) sv.push_back(NumberAs<J>(v));
  idj["singular_values"] = std::move(sv);
  idj["order"] = id.order;
  idj["condition_number"] = NumberAs<J>(id.condition_number);
  idj["rank"] = id.rank;
  J nds = J::array();
  for (const NullDirection& nd : id.null_directions) {
    J x;
    x["singular_value"] = NumberAs<J>(nd.singular_value);
    J comp = J::object();
    for (std::size_t k = 0; k < nd.names.size(); ++k) comp[nd.names[k]] = NumberAs<J>(nd.components[k]);
    x["parameters"] = std::move(comp);
    nds.push_back(std::move(x));
  }
  idj["null_directions"] = std::move(nds);
  return idj;
}

template <class J>
J SolverImpl(const SolverReport& s) {
  return {{"termination", s.termination},       {"message", s.message},
          {"iterations", s.iterations},         {"starts", s.starts},
          {"starts_agreeing", s.starts_agreeing}, {"prior_passes", s.prior_passes}, {"polish_steps", s.polish_steps},
          {"householder_evaluations", s.householder_evaluations},
          {"initial_objective", NumberAs<J>(s.initial_objective)},
          {"gradient_max_norm", NumberAs<J>(s.gradient_max_norm)}};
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
      q["profile_failure"] = std::move(f);
    }
    if (!p.note.empty()) q["note"] = p.note;
    params[p.name] = std::move(q);
  }
  j["parameters"] = std::move(params);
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
  j["residuals"] = ResidualsImpl<J>(r.residual_diagnostics);
  j["identifiability"] = IdentifiabilityImpl<J>(r.identifiability);
  if (!r.covariance.empty()) {
    const std::size_t p = r.parameters.size();
    J order = J::array();
    for (const auto& q : r.parameters) order.push_back(q.name);
    J m = J::array();
    for (std::size_t a = 0; a < p; ++a) {
      J row = J::array();
      for (std::size_t b = 0; b < p; ++b) row.push_back(Number(r.covariance[a * p + b]));
      m.push_back(std::move(row));
    }
    j["covariance"] = {{"order", std::move(order)}, {"matrix", std::move(m)}};
  }
  j["solver"] = SolverImpl<J>(r.solver);
  return j;
}
}  // namespace

nlohmann::json ToJson(const FitResult& r) { return ToJsonImpl<nlohmann::json>(r); }
nlohmann::ordered_json ToOrderedJson(const FitResult& r) {
  return ToJsonImpl<nlohmann::ordered_json>(r);
}
nlohmann::ordered_json ResidualsJson(const FitResult& r) { return ResidualsImpl<nlohmann::ordered_json>(r.residual_diagnostics); }
nlohmann::ordered_json IdentifiabilityJson(const FitResult& r) {
  return IdentifiabilityImpl<nlohmann::ordered_json>(r.identifiability);
}
nlohmann::ordered_json SolverJson(const FitResult& r) { return SolverImpl<nlohmann::ordered_json>(r.solver); }

}  // namespace twistfit::fit
