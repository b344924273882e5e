// Fit(): validation, multi-start, prior re-weighting, bound and identifiability statuses, and the
// statistics of least_squares.h (the Ceres adapter and linear algebra are in solve.cc, the
// profile and bootstrap intervals in intervals.cc). Why things are done this way is said where
// it matters.
#include "twistfit/fit/least_squares.h"

#include <ceres/types.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "twistfit/fit/engine.h"

namespace twistfit::fit {

using internal::Core;
using internal::Decompose;
using internal::EvalData;
using internal::FormatVector;
using internal::MatrixXd;
using internal::Num;
using internal::AugmentedJacobian;
using internal::Polish;
using internal::PseudoInverseNormal;
using internal::RandomStart;
using internal::Rng;
using internal::Solution;
using internal::SolveKind;
using internal::SolveOnce;
using internal::SolveOutcome;
using internal::SumSq;
using internal::Svd;
using internal::kMaxPriorPasses;
using internal::kPriorScaleTolerance;

// ---------------------------------------------------------------------------------------------
const char* ToString(FitStatus s) {
  switch (s) {
    case FitStatus::kOk: return "ok";
    case FitStatus::kNotConverged: return "not_converged";
    case FitStatus::kNotIdentifiable: return "not_identifiable";
    case FitStatus::kInvalidProblem: return "invalid_problem";
    case FitStatus::kEvaluationFailed: return "evaluation_failed";
  }
  return "?";
}
const char* ToString(ParameterStatus s) {
  switch (s) {
    case ParameterStatus::kFree: return "free";
    case ParameterStatus::kFixed: return "fixed";
    case ParameterStatus::kAtBound: return "at_bound";
    case ParameterStatus::kPrior: return "prior";
  }
  return "?";
}
const char* ToString(IntervalKind k) {
  switch (k) {
    case IntervalKind::kNone: return "none";
    case IntervalKind::kWald: return "wald";
    case IntervalKind::kProfile: return "profile";
    case IntervalKind::kBootstrapResidual: return "bootstrap_residual";
    case IntervalKind::kBootstrapBlock: return "bootstrap_block";
  }
  return "?";
}
const char* ToString(IntervalMethod m) {
  switch (m) {
    case IntervalMethod::kWald: return "wald";
    case IntervalMethod::kProfile: return "profile";
    case IntervalMethod::kBootstrap: return "bootstrap";
  }
  return "?";
}
const char* ToString(BoundSide b) {
  switch (b) {
    case BoundSide::kNone: return "none";
    case BoundSide::kLower: return "lower";
    case BoundSide::kUpper: return "upper";
  }
  return "?";
}
std::optional<IntervalMethod> StringToIntervalMethod(const std::string& s) {
  for (IntervalMethod m : {IntervalMethod::kWald, IntervalMethod::kProfile,
                           IntervalMethod::kBootstrap})
    if (s == ToString(m)) return m;
  return std::nullopt;
}

const ParameterResult& FitResult::parameter(const std::string& name) const {
  for (const auto& q : parameters)
    if (q.name == name) return q;
  throw std::out_of_range("FitResult::parameter: no parameter named '" + name + "'");
}

// ---------------------------------------------------------------------------------------------
std::string FitOptions::Validate() const {
  auto bad = [](const char* field, const std::string& value, const char* rule) {
    return std::string("FitOptions.") + field + " = " + value + ": " + rule;
  };
  if (max_iterations < 1) return bad("max_iterations", std::to_string(max_iterations), "must be >= 1");
  if (!(function_tolerance >= 0))
    return bad("function_tolerance", Num(function_tolerance), "must be >= 0");
  if (!(gradient_tolerance >= 0))
    return bad("gradient_tolerance", Num(gradient_tolerance), "must be >= 0");
  if (!(parameter_tolerance >= 0))
    return bad("parameter_tolerance", Num(parameter_tolerance), "must be >= 0");
  if (num_starts < 1) return bad("num_starts", std::to_string(num_starts), "must be >= 1");
  if (!(confidence_level > 0 && confidence_level < 1))
    return bad("confidence_level", Num(confidence_level), "must be in (0, 1)");
  if (bootstrap_samples < 20)
    return bad("bootstrap_samples", std::to_string(bootstrap_samples), "must be >= 20");
  if (block_length < 0) return bad("block_length", std::to_string(block_length), "must be >= 0 (0 = automatic)");
  if (!(rank_tolerance > 0 && rank_tolerance < 1))
    return bad("rank_tolerance", Num(rank_tolerance), "must be in (0, 1)");
  if (!(bound_tolerance >= 0 && bound_tolerance < 1))
    return bad("bound_tolerance", Num(bound_tolerance), "must be in [0, 1)");
  return "";
}

std::string Problem::Validate() const {
  const Model& m = model;
  if (m.num_params < 0) return "Model.num_params = " + std::to_string(m.num_params) + ": must be >= 0";
  if (m.num_residuals < 1)
    return "Model.num_residuals = " + std::to_string(m.num_residuals) + ": must be >= 1";
  if (!m.eval) return "Model.eval: is empty";
  if (static_cast<int>(parameters.size()) != m.num_params)
    return "Problem.parameters has " + std::to_string(parameters.size()) +
           " entries: must equal Model.num_params = " + std::to_string(m.num_params);
  for (std::size_t j = 0; j < parameters.size(); ++j) {
    const ParameterSpec& ps = parameters[j];
    const std::string who = "parameter '" + (ps.name.empty() ? "#" + std::to_string(j) : ps.name) + "'";
    if (ps.name.empty()) return who + ": name is empty";
    for (std::size_t k = 0; k < j; ++k)
      if (parameters[k].name == ps.name) return who + ": name is used twice";
    // A fixed parameter's start is the value the user gave: call it that.
    const std::string start = ps.fixed ? ": the given value " : ": start ";
    if (!std::isfinite(ps.start)) return who + start + Num(ps.start) + " is not finite";
    if (std::isnan(ps.lower) || std::isnan(ps.upper) || !(ps.lower <= ps.upper))
      return who + ": bounds [" + Num(ps.lower) + ", " + Num(ps.upper) +
             "] are not ordered (need lower <= upper)";
    if (!(ps.lower <= ps.start && ps.start <= ps.upper))
      return who + start + Num(ps.start) + " is outside its bounds [" + Num(ps.lower) + ", " +
             Num(ps.upper) + "]";
    if (!ps.fixed && ps.lower == ps.upper)
      return who + ": bounds [" + Num(ps.lower) + ", " + Num(ps.upper) +
             "] are empty for a free parameter (fix it instead)";
    if (!(ps.scale >= 0) || !std::isfinite(ps.scale))
      return who + ": scale " + Num(ps.scale) + " must be finite and >= 0 (0 = automatic)";
    if (ps.transform == Transform::kLog) {
      if (!(ps.start > 0)) return who + start + Num(ps.start) + " must be > 0 for Transform::kLog";
      if (!(ps.lower >= 0)) return who + ": lower " + Num(ps.lower) + " must be >= 0 for Transform::kLog";
    }
    if (ps.prior) {
      if (!std::isfinite(ps.prior->mean))
        return who + ": prior mean " + Num(ps.prior->mean) + " is not finite";
      if (!(ps.prior->sd > 0) || !std::isfinite(ps.prior->sd))
        return who + ": prior sd " + Num(ps.prior->sd) + " must be finite and > 0";
    }
  }
  if (!observations.empty() && static_cast<int>(observations.size()) != m.num_residuals)
    return "Problem.observations has " + std::to_string(observations.size()) +
           " entries: must be empty or equal Model.num_residuals = " + std::to_string(m.num_residuals);
  if (!weights.empty() && weights.size() != observations.size())
    return "Problem.weights has " + std::to_string(weights.size()) +
           " entries: must be empty or match Problem.observations (" +
           std::to_string(observations.size()) + ")";
  for (std::size_t i = 0; i < weights.size(); ++i)
    if (!(weights[i] >= 0) || !std::isfinite(weights[i]))
      return "Problem.weights[" + std::to_string(i) + "] = " + Num(weights[i]) + ": must be finite and >= 0";
  for (std::size_t i = 0; i < segment_starts.size(); ++i) {
    const int s = segment_starts[i];
    if (s < 0 || s >= m.num_residuals || (i > 0 && s <= segment_starts[i - 1]))
      return "Problem.segment_starts[" + std::to_string(i) + "] = " + std::to_string(s) +
             ": must be strictly increasing and in [0, " + std::to_string(m.num_residuals) + ")";
  }
  return "";
}


FitResult Fit(const Problem& pb, const FitOptions& opt) {
  FitResult res;
  res.confidence_level = opt.confidence_level;
  if (std::string e = opt.Validate(); !e.empty()) {
    res.status = FitStatus::kInvalidProblem;
    res.message = e;
    return res;
  }
  if (std::string e = pb.Validate(); !e.empty()) {
    res.status = FitStatus::kInvalidProblem;
    res.message = e;
    return res;
  }
  Core core(pb, opt);
  core.n = pb.model.num_residuals;
  core.p = pb.model.num_params;
  core.map.scale.resize(core.p);
  core.map.transform.resize(core.p);
  std::vector<int> free_idx;
  for (int j = 0; j < core.p; ++j) {
    const ParameterSpec& ps = pb.parameters[j];
    core.map.transform[j] = ps.transform;
    core.map.scale[j] = ps.scale > 0 ? ps.scale : (ps.start != 0 ? std::abs(ps.start) : 1.0);
    if (!ps.fixed) {
      free_idx.push_back(j);
      if (ps.prior) core.priors.push_back(j);
    }
  }
  res.n = core.n;
  std::vector<double> start(core.p);
  for (int j = 0; j < core.p; ++j) start[j] = pb.parameters[j].start;
  for (int j = 0; j < core.p; ++j) {
    res.parameters.push_back({});
    ParameterResult& pr = res.parameters.back();
    pr.name = pb.parameters[j].name;
    pr.value = pr.start = start[j];
    pr.status = pb.parameters[j].fixed ? ParameterStatus::kFixed
                : pb.parameters[j].prior ? ParameterStatus::kPrior
                                         : ParameterStatus::kFree;
  }

  // The start must be evaluable. It is evaluated, with the Jacobian, where the first solve will
  // (theta -> solver variable -> theta may move a value by an ulp), which then reuses it.
  internal::Evaluated at_start;
  at_start.theta = start;
  for (int j : free_idx) at_start.theta[j] = core.map.FromU(j, core.map.ToU(j, start[j]));
  std::vector<double>& r0 = at_start.r;
  if (!EvalData(core, at_start.theta, r0, &at_start.J)) {
    res.status = FitStatus::kEvaluationFailed;
    res.message = "the model cannot be evaluated at the start (" + FormatVector(start, pb) +
                  "): non-finite residuals or Jacobian, or eval returned false";
    return res;
  }
  const int p_est = static_cast<int>(free_idx.size());
  const int dof0 = std::max(core.n - p_est, 1);
  {
    const double rms = std::sqrt(SumSq(r0) / core.n);
    core.residual_scale = rms > 1e-300 && std::isfinite(rms) ? rms : 1.0;
  }
  double prior_weight = 1;
  if (!core.priors.empty()) prior_weight = std::max(std::sqrt(SumSq(r0) / dof0), 1e-300);

  // Multi-start.
  Rng rng(opt.seed);
  SolveOutcome best;
  std::vector<double> best_start;
  std::vector<double> objectives;
  for (int s = 0; s < opt.num_starts; ++s) {
    std::vector<double> st = s == 0 ? start : RandomStart(core, start, rng);
    std::vector<double> rs;
    if (s > 0 && !EvalData(core, st, rs, nullptr)) {
      objectives.push_back(kInf);
      continue;
    }
    SolveOutcome o = SolveOnce(core, free_idx, st, nullptr, prior_weight, SolveKind::kMain,
                               s == 0 ? &at_start : nullptr);
    objectives.push_back(o.ok ? o.objective : kInf);
    // The first solve is kept whatever happened (its failure is the message); later ones
    // replace it when they are better.
    if (best_start.empty() || (o.ok && (!best.ok || o.objective < best.objective))) {
      best = std::move(o);
      best_start = st;
    }
  }
  res.solver.starts = static_cast<int>(objectives.size());
  if (!best.ok) {
    res.status = best.termination == ceres::USER_FAILURE ? FitStatus::kEvaluationFailed
                                                         : FitStatus::kNotConverged;
    res.message = "the solver failed: " + best.message;
    res.solver.termination = ceres::TerminationTypeToString(best.termination);
    res.solver.message = best.message;
    return res;
  }
  // Prior passes: express prior residuals in units of the data residuals.
  if (!core.priors.empty()) {
    for (int pass = 0; pass < kMaxPriorPasses; ++pass) {
      std::vector<double> rr;
      EvalData(core, best.theta, rr, nullptr);
      const double s_new = std::max(std::sqrt(SumSq(rr) / dof0), 1e-300);
      if (std::abs(s_new - prior_weight) <= kPriorScaleTolerance * prior_weight) break;
      prior_weight = s_new;
      SolveOutcome o = SolveOnce(core, free_idx, best.theta, nullptr, prior_weight, SolveKind::kMain);
      ++res.solver.prior_passes;
      if (!o.ok) break;
      o.initial_objective = best.initial_objective;
      o.iterations += best.iterations;
      best = std::move(o);
    }
  }
  {
    int agree = 0;
    for (double o : objectives)
      if (std::abs(o - best.objective) <= 1e-6 * std::max(best.objective, 1e-300) ||
          o <= best.objective)
        ++agree;
    res.solver.starts_agreeing = agree;
    if (opt.num_starts > 1 && agree < res.solver.starts)
      res.warnings.push_back(std::to_string(res.solver.starts - agree) + " of " +
                             std::to_string(res.solver.starts) +
                             " starts ended at a higher SSE (local minima); the best is reported");
  }
  res.solver.termination = ceres::TerminationTypeToString(best.termination);
  res.solver.message = best.message;
  res.solver.iterations = best.iterations;
  res.solver.residual_evaluations = best.residual_evaluations;
  res.solver.jacobian_evaluations = best.jacobian_evaluations;
  res.solver.householder_evaluations = best.householder_evaluations;

  // The solution.
  Solution sol;
  sol.theta = best.theta;
  sol.prior_weight = prior_weight;
  sol.side.assign(core.p, BoundSide::kNone);
  if (best.have_final) {
    sol.r = std::move(best.r);
    sol.J = std::move(best.J);
  } else if (!EvalData(core, sol.theta, sol.r, &sol.J)) {
    res.status = FitStatus::kNotConverged;
    res.message = "the model cannot be evaluated at the solver's final point";
    return res;
  }
  res.solver.initial_objective = best.initial_objective;
  sol.objective = best.objective;
  for (int j : free_idx) {
    const ParameterSpec& ps = pb.parameters[j];
    const double u = core.map.ToU(j, sol.theta[j]);
    auto near = [&](double b) {
      const double ub = core.map.ToU(j, b);
      return std::isfinite(ub) && std::abs(u - ub) <= opt.bound_tolerance * std::max(1.0, std::abs(ub));
    };
    if (std::isfinite(ps.lower) && (near(ps.lower) || sol.theta[j] <= ps.lower))
      sol.side[j] = BoundSide::kLower;
    else if (std::isfinite(ps.upper) && (near(ps.upper) || sol.theta[j] >= ps.upper))
      sol.side[j] = BoundSide::kUpper;
    sol.estimated.push_back(j);
    if (sol.side[j] == BoundSide::kNone) sol.interior.push_back(j);
  }
  if (best.termination == ceres::CONVERGENCE)
    res.solver.polish_steps =
        Polish(core, sol.interior, sol.prior_weight, sol.theta, sol.r, sol.J, sol.objective);
  for (int j = 0; j < core.p; ++j) {
    res.parameters[j].value = sol.theta[j];
    res.parameters[j].start = best_start[j];
    if (sol.side[j] != BoundSide::kNone) {
      res.parameters[j].status = ParameterStatus::kAtBound;
      res.parameters[j].bound = sol.side[j];
      res.warnings.push_back("parameter '" + pb.parameters[j].name + "' is at its " +
                             ToString(sol.side[j]) + " bound " + Num(sol.theta[j]) +
                             ": one-sided interval");
    }
  }
  // Gradient at the solution, solver units (informative).
  {
    double g = 0;
    for (int j : sol.interior) {
      double gj = 0;
      for (int i = 0; i < core.n; ++i) gj += sol.J(i, j) * sol.r[i];
      g = std::max(g, std::abs(gj * core.map.Slope(j, sol.theta[j])));
    }
    res.solver.gradient_max_norm = g;
  }

  // Goodness of fit.
  res.p = p_est;
  res.dof = core.n - p_est;
  res.sse = SumSq(sol.r);
  if (res.dof > 0) {
    res.s2 = res.sse / res.dof;
    res.sigma = std::sqrt(res.s2);
  }
  if (!pb.observations.empty()) {
    double sw = 0, swy = 0;
    for (int i = 0; i < core.n; ++i) {
      const double w = pb.weights.empty() ? 1.0 : pb.weights[i];
      sw += w;
      swy += w * pb.observations[i];
    }
    const double ybar = sw > 0 ? swy / sw : 0.0;
    double sst = 0;
    for (int i = 0; i < core.n; ++i) {
      const double w = pb.weights.empty() ? 1.0 : pb.weights[i];
      sst += w * (pb.observations[i] - ybar) * (pb.observations[i] - ybar);
    }
    if (sst > 0) res.r2 = 1 - res.sse / sst;
  }
  {
    const double nn = core.n;
    const double k = p_est + 1;
    // A perfect fit (sse = 0) would give -inf; floor it at the smallest positive double.
    const double sse = std::max(res.sse, std::numeric_limits<double>::min());
    res.log_likelihood = -0.5 * nn * (std::log(2 * M_PI * sse / nn) + 1);
    if (nn - k - 1 > 0) res.aicc = -2 * res.log_likelihood + 2 * k + 2 * k * (k + 1) / (nn - k - 1);
    res.bic = -2 * res.log_likelihood + k * std::log(nn);
  }
  if (opt.keep_residuals) res.residuals = sol.r;

  // Residual diagnostics and the autocorrelation correction.
  ResidualDiagnostics& rd = res.residual_diagnostics;
  rd.durbin_watson = DurbinWatson(sol.r, pb.segment_starts);
  rd.lag1_autocorrelation = Lag1Autocorrelation(sol.r, pb.segment_starts);
  const double rho = rd.lag1_autocorrelation;
  const double z = internal::NormalQuantile(0.975);
  rd.autocorrelated = core.n >= 3 && rho > z / std::sqrt(static_cast<double>(core.n));
  rd.effective_n = core.n;
  const bool correct = rho > 0 && rho < 1 &&
                       (opt.autocorrelation == AutocorrelationCorrection::kAlways ||
                        (opt.autocorrelation == AutocorrelationCorrection::kAuto && rd.autocorrelated));
  double t_dof = res.dof;
  if (correct) {
    rd.effective_n = core.n * (1 - rho) / (1 + rho);
    rd.covariance_inflation = (1 + rho) / (1 - rho);
    rd.correction = "effective_sample_size";
    t_dof = std::floor(rd.effective_n) - p_est;
  } else if (rd.autocorrelated) {
    res.warnings.push_back("residuals are autocorrelated (lag-1 " + Num(rho) +
                           ") but no correction was requested: intervals are too narrow");
  }
  const double c = rd.covariance_inflation;

  // Identifiability and covariance.
  Identifiability& idf = res.identifiability;
  const Svd svd = Decompose(AugmentedJacobian(core, sol.J, sol.interior, sol.prior_weight), sol.interior);
  std::vector<bool> in_null(core.p, false);
  bool asymptote = false;
  std::string asymptote_msg;
  for (int k : sol.interior) idf.order.push_back(pb.parameters[k].name);
  if (!sol.interior.empty()) {
    for (int k = 0; k < svd.sv.size(); ++k)
      idf.singular_values.push_back(svd.sv[k]);
    const double smin = svd.sv[svd.sv.size() - 1];
    idf.condition_number = smin > 0 ? svd.max_sv / smin : kInf;
    idf.rank = 0;
    for (int k = 0; k < svd.sv.size(); ++k) {
      if (svd.sv[k] > opt.rank_tolerance * svd.max_sv && svd.sv[k] > 0) {
        ++idf.rank;
        continue;
      }
      NullDirection nd;
      nd.singular_value = svd.max_sv > 0 ? svd.sv[k] / svd.max_sv : 0.0;
      for (int q = 0; q < svd.V.rows(); ++q) {
        if (std::abs(svd.V(q, k)) > 0.1) {
          nd.names.push_back(pb.parameters[sol.interior[q]].name);
          nd.components.push_back(svd.V(q, k));
          in_null[sol.interior[q]] = true;
        }
      }
      idf.null_directions.push_back(nd);
    }
  }
  // An asymptote: a parameter whose own column vanished although it was not negligible at the
  // winning start (the solver drifted to where the model ignores it, e.g. exp(-b x), b -> inf).
  if (!idf.null_directions.empty()) {
    MatrixXd J0;
    std::vector<double> rstart;
    if (EvalData(core, best_start, rstart, &J0)) {
      auto rel_norm = [&](const MatrixXd& J, const std::vector<double>& th, int j) {
        double mx = 0;
        for (int k : sol.interior)
          mx = std::max(mx, J.col(k).norm() * core.map.Slope(k, th[k]));
        return mx > 0 ? J.col(j).norm() * core.map.Slope(j, th[j]) / mx : 0.0;
      };
      for (int j : sol.interior) {
        if (!in_null[j]) continue;
        const double now = rel_norm(sol.J, sol.theta, j);
        const double then = rel_norm(J0, best_start, j);
        if (now <= opt.rank_tolerance && then > opt.rank_tolerance) {
          asymptote = true;
          asymptote_msg += (asymptote_msg.empty() ? "" : "; ") + std::string("'") +
                           pb.parameters[j].name + "' = " + Num(sol.theta[j]) +
                           " (sensitivity " + Num(now) + " of the largest, " + Num(then) +
                           " at the start)";
        }
      }
    }
  }

  std::vector<double> se(core.p, -1);  // < 0: none
  if (res.dof > 0 && !sol.interior.empty()) {
    const MatrixXd Cn = PseudoInverseNormal(svd, opt.rank_tolerance);
    const int m = static_cast<int>(sol.interior.size());
    res.covariance.assign(static_cast<std::size_t>(core.p) * core.p, 0.0);
    for (int a = 0; a < m; ++a) {
      const int ja = sol.interior[a];
      if (in_null[ja]) continue;
      for (int b = 0; b < m; ++b) {
        const int jb = sol.interior[b];
        if (in_null[jb]) continue;
        res.covariance[static_cast<std::size_t>(ja) * core.p + jb] = c * res.s2 * Cn(a, b);
      }
      se[ja] = std::sqrt(std::max(c * res.s2 * Cn(a, a), 0.0));
    }
  }
  // At-bound parameters: marginal standard error from the matrix including them (one
  // decomposition for all of them).
  if (res.dof > 0 && sol.interior.size() < sol.estimated.size()) {
    const Svd sb = Decompose(AugmentedJacobian(core, sol.J, sol.estimated, sol.prior_weight), sol.estimated);
    const double smin = sb.sv.size() > 0 ? sb.sv[sb.sv.size() - 1] : 0.0;
    if (smin > opt.rank_tolerance * sb.max_sv && smin > 0) {
      const MatrixXd Cb = PseudoInverseNormal(sb, opt.rank_tolerance);
      for (std::size_t q = 0; q < sol.estimated.size(); ++q) {
        const int j = sol.estimated[q];
        if (sol.side[j] != BoundSide::kNone)
          se[j] = std::sqrt(std::max(c * res.s2 * Cb(static_cast<Eigen::Index>(q),
                                                     static_cast<Eigen::Index>(q)), 0.0));
      }
    }
  }

  // Status.
  const bool max_iter = best.termination == ceres::NO_CONVERGENCE;
  if (max_iter) {
    res.status = FitStatus::kNotConverged;
    res.message = "the solver stopped after " + std::to_string(best.iterations) +
                  " iterations without converging (" + best.message + ")";
  } else if (asymptote) {
    res.status = FitStatus::kNotConverged;
    res.message = "not converged to a good fit: the solver ran off to an asymptote where the model "
                  "no longer depends on " + asymptote_msg + "; try another start or bounds";
  } else if (!idf.null_directions.empty()) {
    res.status = FitStatus::kNotIdentifiable;
    std::ostringstream os;
    os << "the data do not determine";
    for (std::size_t k = 0; k < idf.null_directions.size(); ++k) {
      const NullDirection& nd = idf.null_directions[k];
      os << (k ? ";" : "") << " a combination of";
      for (std::size_t q = 0; q < nd.names.size(); ++q)
        os << (q ? "," : "") << " " << nd.names[q] << " (" << Num(nd.components[q]) << ")";
      os << " (relative singular value " << Num(nd.singular_value) << ")";
    }
    res.message = os.str();
  } else {
    res.status = FitStatus::kOk;
    res.message = "converged: " + best.message;
  }
  if (res.dof <= 0)
    res.warnings.push_back("no degrees of freedom (n = " + std::to_string(core.n) + ", p = " +
                           std::to_string(p_est) + "): no standard errors or intervals");
  else if (correct && t_dof < 1)
    res.warnings.push_back("effective sample size " + Num(rd.effective_n) +
                           " leaves no degrees of freedom: no intervals");

  // Wald intervals (always; replaced below by profile / bootstrap when requested).
  const double level = opt.confidence_level;
  const double t2 = t_dof >= 1 ? StudentTQuantile(0.5 + 0.5 * level, t_dof) : -1;
  const double t1 = t_dof >= 1 ? StudentTQuantile(level, t_dof) : -1;
  for (int j : sol.estimated) {
    ParameterResult& pr = res.parameters[j];
    if (in_null[j]) {
      pr.note = "not identifiable: in a near-null direction of the Jacobian";
      continue;
    }
    if (se[j] < 0) {
      pr.note = res.dof <= 0 ? "no degrees of freedom" : "no standard error (singular Jacobian)";
      continue;
    }
    pr.standard_error = se[j];
    if (t2 < 0) {
      pr.note = "no degrees of freedom left for an interval";
      continue;
    }
    if (sol.side[j] == BoundSide::kLower)
      pr.ci = Interval{sol.theta[j], std::min(sol.theta[j] + t1 * se[j], pb.parameters[j].upper), true};
    else if (sol.side[j] == BoundSide::kUpper)
      pr.ci = Interval{std::max(sol.theta[j] - t1 * se[j], pb.parameters[j].lower), sol.theta[j], true};
    else
      pr.ci = Interval{std::max(sol.theta[j] - t2 * se[j], pb.parameters[j].lower),
                       std::min(sol.theta[j] + t2 * se[j], pb.parameters[j].upper), false};
    pr.ci_method = IntervalKind::kWald;
  }
  const bool can_refine = res.status == FitStatus::kOk && t2 > 0;


  internal::IntervalContext ctx;
  ctx.c = c;
  ctx.t1 = t1;
  ctx.t2 = t2;
  ctx.level = level;
  ctx.rho = rho;
  ctx.in_null = in_null;
  if (can_refine && opt.interval_method == IntervalMethod::kProfile)
    internal::ProfileIntervals(core, sol, ctx, res);
  if (can_refine && opt.interval_method == IntervalMethod::kBootstrap)
    internal::BootstrapIntervals(core, sol, ctx, res);
  return res;
}

}  // namespace twistfit::fit
