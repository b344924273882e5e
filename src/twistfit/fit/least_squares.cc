// The engine behind Fit(): a Ceres adapter (one cost function holding every residual, analytic
// Jacobian, LM + DENSE_QR), multi-start, prior re-weighting, and the statistics of
// least_squares.h. Why things are done this way is said where it matters.
#include "twistfit/fit/least_squares.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "twistfit/common/format.h"
#include "twistfit/fit/internal.h"

namespace twistfit::fit {
namespace {

using internal::Rng;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::string Num(double v) { return FormatDouble(v); }

// Prior residuals are re-scaled by the data's s until it changes by less than this.
constexpr double kPriorScaleTolerance = 1e-6;
constexpr int kMaxPriorPasses = 10;
// Function and parameter tolerance of refits (profile, bootstrap).
constexpr double kRefitTolerance = 1e-10;
// Gauss-Newton polish steps after the main LM solve (see Polish).
constexpr int kMaxPolishSteps = 3;
constexpr double kPolishMinGain = 1e-15;  // relative predicted decrease worth an evaluation

// ---------------------------------------------------------------------------------------------
// Parameter mapping theta <-> solver variable u.
struct Mapping {
  std::vector<double> scale;
  std::vector<Transform> transform;

  double ToU(int j, double theta) const {
    if (transform[j] == Transform::kLog) return theta > 0 ? std::log(theta) : -kInf;
    return theta / scale[j];
  }
  double FromU(int j, double u) const {
    return transform[j] == Transform::kLog ? std::exp(u) : u * scale[j];
  }
  // d theta / d u at theta.
  double Slope(int j, double theta) const {
    return transform[j] == Transform::kLog ? theta : scale[j];
  }
};

// Everything the solves share.
struct Core {
  Core(const Problem& problem, const FitOptions& options) : pb(problem), opt(options) {}
  const Problem& pb;
  const FitOptions& opt;
  int n = 0;
  int p = 0;
  Mapping map;
  std::vector<int> priors;    // non-fixed parameters with a prior
  double residual_scale = 1;  // RMS of the data residuals at the start (solver units)
};

// One Ceres cost function for all residuals (docs/performance.md: one block per point costs
// ~0.7 ms of overhead per 1000 points). Parameter block: the solver variables of `active`.
// Rows: n data residuals (+ offsets, for the bootstrap), then one row per prior, all divided by
// Core::residual_scale so that the solver sees residuals of order one (Ceres's gradient
// tolerance is absolute). Ceres itself rejects non-finite residuals and Jacobians.
class AllResiduals final : public ceres::CostFunction {
 public:
  AllResiduals(const Core& core, const std::vector<int>& active, const std::vector<double>& base,
               const std::vector<double>* offsets, double prior_weight)
      : core_(core),
        active_(active),
        theta_(base),
        offsets_(offsets),
        prior_weight_(prior_weight),
        inv_scale_(1 / core.residual_scale),
        eager_(core.opt.jacobian_with_residuals),
        raw_(static_cast<std::size_t>(core.n), 0.0),
        acc_r_(static_cast<std::size_t>(core.n), 0.0),
        jac_(static_cast<std::size_t>(core.n) * core.p, 0.0),
        acc_jac_(static_cast<std::size_t>(core.n) * core.p, 0.0),
        slope_(active.size(), 0.0) {
    set_num_residuals(core.n + static_cast<int>(core.priors.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(active.size()));
  }

  // Ceres evaluates the cost at a candidate and, when it accepts the step, the cost and
  // Jacobian at the same point again. With FitOptions::jacobian_with_residuals the model
  // computes the Jacobian every time and the second request is served from the cache.
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int m = static_cast<int>(active_.size());
    const int n = core_.n, p = core_.p;
    const double* u = parameters[0];
    const bool want_jac = jacobians != nullptr && jacobians[0] != nullptr;
    const bool hit = want_jac && cache_valid_ && std::equal(u, u + m, cache_u_.begin());
    if (!hit) {
      for (int k = 0; k < m; ++k) theta_[active_[k]] = core_.map.FromU(active_[k], u[k]);
      const bool compute_jac = want_jac || eager_;
      cache_valid_ = false;
      if (!core_.pb.model.eval(theta_.data(), raw_.data(), compute_jac ? jac_.data() : nullptr))
        return false;
      cache_u_.assign(u, u + m);
      cache_valid_ = compute_jac;
    }
    if (want_jac) {  // an accepted point: keep its data residuals and Jacobian (TakeLast)
      std::swap(jac_, acc_jac_);
      std::swap(raw_, acc_r_);
      acc_theta_ = theta_;
      acc_valid_ = true;
      cache_valid_ = false;
    }
    const std::vector<double>& raw = want_jac ? acc_r_ : raw_;
    if (offsets_ != nullptr)
      for (int i = 0; i < n; ++i) residuals[i] = (raw[i] + (*offsets_)[i]) * inv_scale_;
    else
      for (int i = 0; i < n; ++i) residuals[i] = raw[i] * inv_scale_;
    for (std::size_t q = 0; q < core_.priors.size(); ++q) {
      const int j = core_.priors[q];
      const GaussianPrior& pr = *core_.pb.parameters[j].prior;
      residuals[n + q] = inv_scale_ * prior_weight_ * (theta_[j] - pr.mean) / pr.sd;
    }
    if (!want_jac) return true;
    double* J = jacobians[0];
    for (int k = 0; k < m; ++k)
      slope_[k] = inv_scale_ * core_.map.Slope(active_[k], theta_[active_[k]]);
    for (int i = 0; i < n; ++i) {
      const double* src = &acc_jac_[static_cast<std::size_t>(i) * p];
      double* dst = J + static_cast<std::size_t>(i) * m;
      for (int k = 0; k < m; ++k) dst[k] = src[active_[k]] * slope_[k];
    }
    for (std::size_t q = 0; q < core_.priors.size(); ++q) {
      double* dst = J + (static_cast<std::size_t>(n) + q) * m;
      const int j = core_.priors[q];
      for (int k = 0; k < m; ++k)
        dst[k] = active_[k] == j ? prior_weight_ / core_.pb.parameters[j].prior->sd * slope_[k]
                                 : 0.0;
    }
    return true;
  }

  // The data residuals and full model Jacobian of the last accepted point, when it is exactly
  // theta (normally the solution): saves one model evaluation per fit.
  bool TakeLast(const std::vector<double>& theta, std::vector<double>* r, RowMajorMatrix* J) {
    if (!acc_valid_ || acc_theta_ != theta) return false;
    *r = acc_r_;
    *J = Eigen::Map<const RowMajorMatrix>(acc_jac_.data(), core_.n, core_.p);
    return true;
  }

 private:
  const Core& core_;
  const std::vector<int>& active_;
  mutable std::vector<double> theta_;
  const std::vector<double>* offsets_;
  double prior_weight_;
  double inv_scale_;
  bool eager_;
  mutable std::vector<double> raw_, acc_r_;      // data residuals: latest, last accepted
  mutable std::vector<double> jac_, acc_jac_;    // model Jacobians, n x p row-major
  mutable std::vector<double> slope_;
  mutable std::vector<double> cache_u_;
  mutable bool cache_valid_ = false;             // jac_ and raw_ are at cache_u_
  mutable std::vector<double> acc_theta_;
  mutable bool acc_valid_ = false;
};

struct SolveOutcome {
  std::vector<double> theta;  // all parameters
  double objective = 0;       // data SSE + prior terms (= 2 * Ceres cost)
  double initial_objective = 0;
  ceres::TerminationType termination = ceres::FAILURE;
  std::string message;
  int iterations = 0;
  int residual_evaluations = 0;
  int jacobian_evaluations = 0;
  bool ok = false;  // the solver produced a usable point (CONVERGENCE or NO_CONVERGENCE)
  bool have_final = false;  // r and J below are at theta
  std::vector<double> r;
  RowMajorMatrix J;
};

// Refits (profile points, bootstrap replicates) start next to their optimum and only need the
// objective to ~1e-10: looser tolerances than the main fit.
enum class SolveKind { kMain, kRefit };

// Solves with the parameters in `active` free (the others held at `start`).
SolveOutcome SolveOnce(const Core& core, const std::vector<int>& active,
                       const std::vector<double>& start, const std::vector<double>* offsets,
                       double prior_weight, SolveKind kind = SolveKind::kRefit) {
  SolveOutcome out;
  out.theta = start;
  AllResiduals cost(core, active, start, offsets, prior_weight);
  const int m = static_cast<int>(active.size());
  std::vector<double> u(static_cast<std::size_t>(m));
  for (int k = 0; k < m; ++k) u[k] = core.map.ToU(active[k], start[active[k]]);
  const int rows = cost.num_residuals();
  std::vector<double> r(static_cast<std::size_t>(rows));
  if (m == 0) {
    const double* params[] = {u.data()};
    out.ok = cost.Evaluate(params, r.data(), nullptr);
    double s = 0;
    for (double v : r) s += v * v;
    out.objective = out.initial_objective = s * core.residual_scale * core.residual_scale;
    out.termination = ceres::CONVERGENCE;
    out.message = "nothing to estimate";
    return out;
  }
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddResidualBlock(&cost, nullptr, u.data());
  for (int k = 0; k < m; ++k) {
    const ParameterSpec& ps = core.pb.parameters[active[k]];
    const double lo = core.map.ToU(active[k], ps.lower);
    const double hi = core.map.ToU(active[k], ps.upper);
    if (std::isfinite(lo)) problem.SetParameterLowerBound(u.data(), k, lo);
    if (std::isfinite(hi)) problem.SetParameterUpperBound(u.data(), k, hi);
  }
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = core.opt.max_iterations;
  so.function_tolerance = core.opt.function_tolerance;
  so.gradient_tolerance = core.opt.gradient_tolerance;
  so.parameter_tolerance = core.opt.parameter_tolerance;
  if (kind == SolveKind::kRefit) {
    so.function_tolerance = std::max(so.function_tolerance, kRefitTolerance);
    so.parameter_tolerance = std::max(so.parameter_tolerance, kRefitTolerance);
  }
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.termination = summary.termination_type;
  out.message = summary.message;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.residual_evaluations = summary.num_residual_evaluations;
  out.jacobian_evaluations = summary.num_jacobian_evaluations;
  const double rs2 = core.residual_scale * core.residual_scale;
  out.initial_objective = 2 * summary.initial_cost * rs2;
  out.objective = 2 * summary.final_cost * rs2;
  out.ok = summary.termination_type == ceres::CONVERGENCE ||
           summary.termination_type == ceres::NO_CONVERGENCE;
  for (int k = 0; k < m; ++k) out.theta[active[k]] = core.map.FromU(active[k], u[k]);
  if (kind == SolveKind::kMain) out.have_final = cost.TakeLast(out.theta, &out.r, &out.J);
  return out;
}

// Data residuals (and optionally the full n x p Jacobian) at theta.
bool EvalData(const Core& core, const std::vector<double>& theta, std::vector<double>& r,
              RowMajorMatrix* J) {
  r.assign(static_cast<std::size_t>(core.n), 0.0);
  if (J != nullptr) J->setZero(core.n, core.p);
  if (!core.pb.model.eval(theta.data(), r.data(), J != nullptr ? J->data() : nullptr))
    return false;
  for (double v : r)
    if (!std::isfinite(v)) return false;
  if (J != nullptr && !J->allFinite()) return false;
  return true;
}

double SumSq(const std::vector<double>& r) {
  double s = 0;
  for (double v : r) s += v * v;
  return s;
}

std::string FormatVector(const std::vector<double>& theta, const Problem& pb) {
  std::ostringstream os;
  for (std::size_t j = 0; j < theta.size(); ++j)
    os << (j ? ", " : "") << pb.parameters[j].name << " = " << Num(theta[j]);
  return os.str();
}

// A random start for multi-start restart k (see FitOptions::num_starts).
std::vector<double> RandomStart(const Core& core, const std::vector<double>& start, Rng& rng) {
  std::vector<double> t = start;
  for (int j = 0; j < core.p; ++j) {
    const ParameterSpec& ps = core.pb.parameters[j];
    if (ps.fixed) continue;
    double v;
    if (std::isfinite(ps.lower) && std::isfinite(ps.upper)) {
      if (ps.transform == Transform::kLog && ps.lower > 0)
        v = std::exp(std::log(ps.lower) + rng.Uniform() * std::log(ps.upper / ps.lower));
      else
        v = ps.lower + rng.Uniform() * (ps.upper - ps.lower);
    } else if (start[j] != 0) {
      v = start[j] * std::pow(10.0, rng.Normal());
    } else {
      v = rng.Normal() * core.map.scale[j];
    }
    t[j] = std::clamp(v, ps.lower, ps.upper);
  }
  return t;
}

// SVD of the column-equilibrated Jacobian J D over the columns `cols` (plus prior rows).
struct Svd {
  std::vector<int> cols;
  VectorXd d;        // D: 1 / column norm (1 for a vanished column)
  VectorXd sv;       // singular values, descending
  MatrixXd V;        // right singular vectors (columns)
  VectorXd col_norm; // the raw column norms
  double max_sv = 0;
};

MatrixXd AugmentedJacobian(const Core& core, const RowMajorMatrix& J, const std::vector<int>& cols,
                           double prior_weight) {
  const int m = static_cast<int>(cols.size());
  int extra = 0;
  for (int j : core.priors)
    if (std::find(cols.begin(), cols.end(), j) != cols.end()) ++extra;
  MatrixXd A = MatrixXd::Zero(core.n + extra, m);
  for (int k = 0; k < m; ++k) A.col(k).head(core.n) = J.col(cols[k]);
  int row = core.n;
  for (int j : core.priors) {
    auto it = std::find(cols.begin(), cols.end(), j);
    if (it == cols.end()) continue;
    A(row++, it - cols.begin()) = prior_weight / core.pb.parameters[j].prior->sd;
  }
  return A;
}

Svd Decompose(const MatrixXd& A, const std::vector<int>& cols) {
  Svd s;
  s.cols = cols;
  const int m = static_cast<int>(cols.size());
  s.col_norm = A.colwise().norm().transpose();
  const double max_norm = m > 0 ? s.col_norm.maxCoeff() : 0.0;
  s.d.resize(m);
  for (int k = 0; k < m; ++k)
    s.d[k] = (s.col_norm[k] > 1e-300 && s.col_norm[k] > 1e-30 * max_norm) ? 1 / s.col_norm[k]
                                                                           : 1.0;
  if (m == 0) return s;
  const MatrixXd As = A * s.d.asDiagonal();
  Eigen::JacobiSVD<MatrixXd, Eigen::ColPivHouseholderQRPreconditioner> svd(As,
                                                                           Eigen::ComputeFullV);
  s.sv = svd.singularValues();
  s.V = svd.matrixV();
  s.max_sv = s.sv.size() > 0 ? s.sv[0] : 0.0;
  return s;
}

// (J^T J)^+ restricted to the directions with sv > tol * max (D V S^-2 V^T D).
MatrixXd PseudoInverseNormal(const Svd& s, double tol) {
  const int m = static_cast<int>(s.cols.size());
  MatrixXd Ms = MatrixXd::Zero(m, m);
  for (int k = 0; k < s.sv.size(); ++k) {
    if (!(s.sv[k] > tol * s.max_sv) || s.sv[k] <= 0) continue;
    Ms += s.V.col(k) * s.V.col(k).transpose() / (s.sv[k] * s.sv[k]);
  }
  return s.d.asDiagonal() * Ms * s.d.asDiagonal();
}

// Gauss-Newton polish of the LM solution: undamped steps -(J_u D)^+ r (rank-revealing SVD,
// column-equilibrated, solver units), each accepted only when it lowers the objective. LM
// stops on its function tolerance when damped steps stall in a flat valley (NIST ENSO needs
// |d cost|/cost ~ 1e-15 for 6 digits); near the optimum an undamped step gets the last digits
// for one model evaluation, which lets the default tolerances stay moderate.
// `cols`: interior estimated parameters. Updates theta, r, J, objective; returns the steps taken.
int Polish(const Core& core, const std::vector<int>& cols, double prior_weight,
           std::vector<double>& theta, std::vector<double>& r, RowMajorMatrix& J,
           double& objective) {
  const int m = static_cast<int>(cols.size());
  if (m == 0) return 0;
  auto prior_terms = [&](const std::vector<double>& th, VectorXd* rows) {
    double s = 0;
    if (rows != nullptr) rows->resize(static_cast<Eigen::Index>(core.priors.size()));
    for (std::size_t q = 0; q < core.priors.size(); ++q) {
      const int j = core.priors[q];
      const GaussianPrior& pr = *core.pb.parameters[j].prior;
      const double v = prior_weight * (th[j] - pr.mean) / pr.sd;
      if (rows != nullptr) (*rows)[static_cast<Eigen::Index>(q)] = v;
      s += v * v;
    }
    return s;
  };
  objective = SumSq(r) + prior_terms(theta, nullptr);  // same arithmetic as the candidates
  int steps = 0;
  for (int it = 0; it < kMaxPolishSteps; ++it) {
    MatrixXd A = AugmentedJacobian(core, J, cols, prior_weight);
    VectorXd rr(A.rows());
    for (int i = 0; i < core.n; ++i) rr[i] = r[i];
    {
      VectorXd pr;
      prior_terms(theta, &pr);
      int row = core.n;
      for (std::size_t q = 0; q < core.priors.size(); ++q)
        if (std::find(cols.begin(), cols.end(), core.priors[q]) != cols.end())
          rr[row++] = pr[static_cast<Eigen::Index>(q)];
    }
    for (int k = 0; k < m; ++k) A.col(k) *= core.map.Slope(cols[k], theta[cols[k]]);
    const Svd svd = Decompose(A, cols);
    if (svd.sv.size() == 0 || !(svd.sv[svd.sv.size() - 1] > core.opt.rank_tolerance * svd.max_sv))
      return steps;  // rank deficient: leave it to the identifiability report
    // delta = -D V S^-1 U^T r = -D V S^-2 V^T D A^T r.
    const VectorXd g = svd.d.asDiagonal() * (A.transpose() * rr);
    const VectorXd vg = svd.V.transpose() * g;
    VectorXd z = vg;
    for (int k = 0; k < z.size(); ++k) z[k] /= svd.sv[k] * svd.sv[k];
    // The decrease the linearised model predicts, |U^T r|^2: when it is at rounding level the
    // step cannot help, and the evaluation is saved.
    if (!(z.dot(vg) > kPolishMinGain * objective)) return steps;
    const VectorXd delta = -(svd.d.asDiagonal() * (svd.V * z));
    std::vector<double> cand = theta;
    for (int k = 0; k < m; ++k) {
      const int j = cols[k];
      const ParameterSpec& ps = core.pb.parameters[j];
      cand[j] = core.map.FromU(j, core.map.ToU(j, theta[j]) + delta[k]);
      if (!(cand[j] > ps.lower && cand[j] < ps.upper)) return steps;
    }
    if (cand == theta) return steps;
    std::vector<double> rc;
    RowMajorMatrix Jc;
    if (!EvalData(core, cand, rc, &Jc)) return steps;
    const double obj = SumSq(rc) + prior_terms(cand, nullptr);
    if (!(obj < objective)) return steps;
    const double gain = (objective - obj) / objective;
    theta = std::move(cand);
    r = std::move(rc);
    J = std::move(Jc);
    objective = obj;
    ++steps;
    if (gain < kPolishMinGain) break;
  }
  return steps;
}

}  // namespace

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
    if (!std::isfinite(ps.start)) return who + ": start " + Num(ps.start) + " is not finite";
    if (std::isnan(ps.lower) || std::isnan(ps.upper) || !(ps.lower <= ps.upper))
      return who + ": bounds [" + Num(ps.lower) + ", " + Num(ps.upper) +
             "] are not ordered (need lower <= upper)";
    if (!(ps.lower <= ps.start && ps.start <= ps.upper))
      return who + ": start " + Num(ps.start) + " is outside its bounds [" + Num(ps.lower) + ", " +
             Num(ps.upper) + "]";
    if (!ps.fixed && ps.lower == ps.upper)
      return who + ": bounds [" + Num(ps.lower) + ", " + Num(ps.upper) +
             "] are empty for a free parameter (fix it instead)";
    if (!(ps.scale >= 0) || !std::isfinite(ps.scale))
      return who + ": scale " + Num(ps.scale) + " must be finite and >= 0 (0 = automatic)";
    if (ps.transform == Transform::kLog) {
      if (!(ps.start > 0)) return who + ": start " + Num(ps.start) + " must be > 0 for Transform::kLog";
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

// ---------------------------------------------------------------------------------------------
namespace {

// State of one Fit() call after the main solve; the interval methods work on it.
struct Solution {
  std::vector<double> theta;
  std::vector<double> r;      // data residuals
  RowMajorMatrix J;           // n x p
  double objective = 0;       // data SSE + prior terms at theta
  double prior_weight = 1;
  std::vector<int> estimated; // free, prior and at-bound parameters
  std::vector<int> interior;  // estimated and not at a bound
  std::vector<BoundSide> side;
};

// The profile of parameter j on one side (dir = +1 / -1): returns the endpoint, or nullopt with
// a reason. `target` is the allowed rise of the objective.
struct ProfileEnd {
  std::optional<double> value;
  bool at_bound = false;
  std::string reason;
};

// `slope[k]` = C_kj / C_jj: the linearised path of the other parameters along the profile
// (the conditional mean), used to warm-start each refit; zeros when unknown.
ProfileEnd ProfileSide(const Core& core, const Solution& sol, int j, int dir, double target,
                       double step0, const std::vector<double>& slope, std::string* warning) {
  ProfileEnd end;
  const ParameterSpec& ps = core.pb.parameters[j];
  std::vector<int> active;
  for (int k : sol.estimated)
    if (k != j) active.push_back(k);
  const double t0 = sol.theta[j];
  const double bound = dir > 0 ? ps.upper : ps.lower;
  const double root_target = std::sqrt(target);
  std::vector<double> warm = sol.theta;
  // h(delta) = sqrt(S(t0 + dir delta) - S_min): close to linear in delta near the optimum.
  auto h = [&](double delta, bool* ok) {
    std::vector<double> st = warm;
    st[j] = t0 + dir * delta;
    for (int k : active) {
      const ParameterSpec& pk = core.pb.parameters[k];
      st[k] = std::clamp(warm[k] + slope[k] * (st[j] - warm[j]), pk.lower, pk.upper);
    }
    SolveOutcome o = SolveOnce(core, active, st, nullptr, sol.prior_weight);
    *ok = o.ok;
    if (!o.ok) return 0.0;
    if (o.objective < sol.objective * (1 - 1e-9) && warning != nullptr && warning->empty())
      *warning = "profile of '" + ps.name + "' found a lower SSE (" + Num(o.objective) +
                 " < " + Num(sol.objective) + "): the fit may not be at the global minimum";
    warm = o.theta;
    return std::sqrt(std::max(o.objective - sol.objective, 0.0));
  };
  const double room = std::isfinite(bound) ? std::abs(bound - t0) : kInf;
  double lo = 0, hlo = 0;  // bracket: h(lo) < root_target <= h(hi)
  double delta = std::min(step0, room);
  double hi = -1, hhi = 0;
  bool ok = true;
  for (int it = 0; it < 60; ++it) {
    const double hv = h(delta, &ok);
    if (!ok) {
      end.reason = "refit failed at " + ps.name + " = " + Num(t0 + dir * delta);
      return end;
    }
    if (hv >= root_target) {
      hi = delta;
      hhi = hv;
      break;
    }
    if (delta >= room) {  // the bound is inside the interval: one-sided
      end.value = bound;
      end.at_bound = true;
      return end;
    }
    // Secant extrapolation from the last two points, at least doubling the step.
    double next = hv > hlo ? delta + (root_target - hv) * (delta - lo) / (hv - hlo) : 2 * delta;
    next = std::max(next * 1.1, 2 * delta);
    lo = delta;
    hlo = hv;
    delta = std::min(next, room);
    if (delta > 1e12 * (std::abs(t0) + core.map.scale[j])) break;
  }
  if (hi < 0) {
    end.reason = "the SSE does not rise enough on this side (unbounded profile)";
    return end;
  }
  // Illinois (modified regula falsi) on h(delta) - root_target within [lo, hi].
  double flo = hlo - root_target, fhi = hhi - root_target;
  int side = 0;
  double x = hi;
  for (int it = 0; it < 50; ++it) {
    x = (lo * fhi - hi * flo) / (fhi - flo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double fx = h(x, &ok) - root_target;
    if (!ok) {
      end.reason = "refit failed at " + ps.name + " = " + Num(t0 + dir * x);
      return end;
    }
    if (std::abs(fx) <= 1e-6 * root_target || (hi - lo) <= 1e-10 * (std::abs(t0) + hi)) break;
    if ((fx > 0) == (fhi > 0)) {
      hi = x;
      fhi = fx;
      if (side == -1) flo *= 0.5;
      side = -1;
    } else {
      lo = x;
      flo = fx;
      if (side == 1) fhi *= 0.5;
      side = 1;
    }
  }
  end.value = t0 + dir * x;
  return end;
}

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  // Type 7 (linear interpolation between order statistics, R's default).
  const double h = (static_cast<double>(v.size()) - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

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

  // The start must be evaluable.
  std::vector<double> r0;
  if (!EvalData(core, start, r0, nullptr)) {
    res.status = FitStatus::kEvaluationFailed;
    res.message = "the model cannot be evaluated at the start (" + FormatVector(start, pb) +
                  "): non-finite residuals or eval returned false";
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
    SolveOutcome o = SolveOnce(core, free_idx, st, nullptr, prior_weight, SolveKind::kMain);
    if (o.termination == ceres::USER_FAILURE && s == 0 && opt.num_starts == 1) {
      best = o;
      best_start = st;
      break;
    }
    objectives.push_back(o.ok ? o.objective : kInf);
    if (o.ok && (!best.ok || o.objective < best.objective)) {
      best = std::move(o);
      best_start = st;
    } else if (!best.ok && best_start.empty()) {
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
  const MatrixXd A = AugmentedJacobian(core, sol.J, sol.interior, sol.prior_weight);
  const Svd svd = Decompose(A, sol.interior);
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
    RowMajorMatrix J0;
    std::vector<double> rstart;
    if (EvalData(core, best_start, rstart, &J0)) {
      auto rel_norm = [&](const RowMajorMatrix& J, const std::vector<double>& th, int j) {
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
  // At-bound parameters: marginal standard error from the matrix including them.
  if (res.dof > 0) {
    for (int j : sol.estimated) {
      if (sol.side[j] == BoundSide::kNone) continue;
      const MatrixXd Ab = AugmentedJacobian(core, sol.J, sol.estimated, sol.prior_weight);
      const Svd sb = Decompose(Ab, sol.estimated);
      const double smin = sb.sv.size() > 0 ? sb.sv[sb.sv.size() - 1] : 0.0;
      if (smin > opt.rank_tolerance * sb.max_sv && smin > 0) {
        const MatrixXd Cb = PseudoInverseNormal(sb, opt.rank_tolerance);
        const auto q = std::find(sol.estimated.begin(), sol.estimated.end(), j) - sol.estimated.begin();
        se[j] = std::sqrt(std::max(c * res.s2 * Cb(q, q), 0.0));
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

  // Profile likelihood.
  if (can_refine && opt.interval_method == IntervalMethod::kProfile) {
    for (int j : sol.estimated) {
      ParameterResult& pr = res.parameters[j];
      const bool atb = sol.side[j] != BoundSide::kNone;
      const double q = atb ? t1 * t1 : t2 * t2;
      const double target = c * res.s2 * q;
      const double step = pr.standard_error ? std::sqrt(q) * *pr.standard_error
                                            : 0.1 * core.map.scale[j];
      std::vector<double> slope(core.p, 0.0);
      const std::size_t P = static_cast<std::size_t>(core.p);
      if (!res.covariance.empty() && res.covariance[j * P + j] > 0)
        for (int k = 0; k < core.p; ++k)
          slope[k] = res.covariance[k * P + j] / res.covariance[j * P + j];
      std::string warn;
      Interval iv{sol.theta[j], sol.theta[j], atb};
      bool good = true;
      std::string why;
      for (int dir : {-1, +1}) {
        if ((dir < 0 && sol.side[j] == BoundSide::kLower) || (dir > 0 && sol.side[j] == BoundSide::kUpper))
          continue;
        ProfileEnd e =
            ProfileSide(core, sol, j, dir, target, std::max(step, 1e-300), slope, &warn);
        if (!e.value) {
          good = false;
          why = e.reason;
          break;
        }
        (dir < 0 ? iv.lower : iv.upper) = *e.value;
        if (e.at_bound) iv.one_sided = true;
      }
      if (!warn.empty()) res.warnings.push_back(warn);
      if (good) {
        pr.ci = iv;
        pr.ci_method = IntervalKind::kProfile;
      } else {
        res.warnings.push_back("profile interval of '" + pr.name + "' failed (" + why + ")" +
                               (pr.ci ? ": the Wald interval is reported" : ""));
      }
    }
  }

  // Bootstrap.
  if (can_refine && opt.interval_method == IntervalMethod::kBootstrap) {
    const bool block = opt.bootstrap_kind == BootstrapKind::kBlock ||
                       (opt.bootstrap_kind == BootstrapKind::kAuto && rd.autocorrelated);
    const int n = core.n;
    int L = 1;
    if (block) {
      if (opt.block_length > 0) {
        L = opt.block_length;
      } else {
        // Carlstein (1986) for AR(1): L = (2 rho / (1 - rho^2))^(2/3) n^(1/3).
        const double rr = std::clamp(rho, 0.0, 0.99);
        const double base = rr > 0 ? std::pow(2 * rr / (1 - rr * rr), 2.0 / 3.0) : 1.0;
        L = static_cast<int>(std::lround(base * std::cbrt(static_cast<double>(n))));
      }
      L = std::clamp(L, 1, std::max(1, n / 2));
      rd.block_length = L;
    }
    // Centred residuals, inflated by sqrt(n / dof) for the variance lost to fitting.
    double mean = 0;
    for (double v : sol.r) mean += v;
    mean /= n;
    const double infl = std::sqrt(static_cast<double>(n) / res.dof);
    std::vector<double> e(n);
    for (int i = 0; i < n; ++i) e[i] = (sol.r[i] - mean) * infl;
    std::vector<int> seg = pb.segment_starts;
    if (seg.empty() || seg[0] != 0) seg.insert(seg.begin(), 0);
    seg.push_back(n);
    Rng brng(opt.seed ^ 0xb0075742ULL);
    std::vector<std::vector<double>> draws(core.p);
    std::vector<double> off(n);
    int failed = 0;
    for (int b = 0; b < opt.bootstrap_samples; ++b) {
      if (!block) {
        for (int i = 0; i < n; ++i) off[i] = e[brng.Below(static_cast<std::uint64_t>(n))] - sol.r[i];
      } else {
        for (std::size_t s = 0; s + 1 < seg.size(); ++s) {
          const int a0 = seg[s], a1 = seg[s + 1], len = a1 - a0;
          const int Ls = std::min(L, len);
          int i = a0;
          while (i < a1) {
            const int st = a0 + static_cast<int>(brng.Below(static_cast<std::uint64_t>(len - Ls + 1)));
            for (int k = 0; k < Ls && i < a1; ++k, ++i) off[i] = e[st + k] - sol.r[i];
          }
        }
      }
      SolveOutcome o = SolveOnce(core, sol.estimated, sol.theta, &off, sol.prior_weight);
      if (!o.ok) {
        ++failed;
        continue;
      }
      for (int j : sol.estimated) draws[j].push_back(o.theta[j]);
    }
    const int good = opt.bootstrap_samples - failed;
    if (failed > 0)
      res.warnings.push_back(std::to_string(failed) + " of " + std::to_string(opt.bootstrap_samples) +
                             " bootstrap refits failed and were left out");
    if (good >= 20) {
      if (block) rd.correction = "block_bootstrap";
      else if (rd.correction == "effective_sample_size") rd.correction = "none";
      for (int j : sol.estimated) {
        ParameterResult& pr = res.parameters[j];
        const std::vector<double>& d = draws[j];
        double m = 0, v = 0;
        for (double x : d) m += x;
        m /= static_cast<double>(d.size());
        for (double x : d) v += (x - m) * (x - m);
        pr.bootstrap_sd = std::sqrt(v / (static_cast<double>(d.size()) - 1));
        if (sol.side[j] == BoundSide::kLower)
          pr.ci = Interval{sol.theta[j], Quantile(d, level), true};
        else if (sol.side[j] == BoundSide::kUpper)
          pr.ci = Interval{Quantile(d, 1 - level), sol.theta[j], true};
        else
          pr.ci = Interval{Quantile(d, 0.5 - 0.5 * level), Quantile(d, 0.5 + 0.5 * level), false};
        pr.ci_method = block ? IntervalKind::kBootstrapBlock : IntervalKind::kBootstrapResidual;
        if (!pr.note.empty() && in_null[j]) pr.ci.reset();
      }
    } else {
      res.warnings.push_back("too few successful bootstrap refits: Wald intervals are reported");
    }
  }
  return res;
}

}  // namespace twistfit::fit
