// The Ceres adapter and the linear algebra of the fit layer: one cost function holding every
// residual (analytic Jacobian, LM + DENSE_QR), the column-equilibrated SVD behind covariance and
// identifiability, and the Gauss-Newton polish. Why things are done this way is said where it
// matters; the contract is in least_squares.h.
#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "twistfit/fit/engine.h"

namespace twistfit::fit::internal {
namespace {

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


}  // namespace

// Solves with the parameters in `active` free (the others held at `start`).
SolveOutcome SolveOnce(const Core& core, const std::vector<int>& active,
                       const std::vector<double>& start, const std::vector<double>* offsets,
                       double prior_weight, SolveKind kind) {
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


}  // namespace twistfit::fit::internal
