#include "twistfit/analysis/torsion_fit.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <span>

#include "twistfit/analysis/lack_of_fit.h"
#include "twistfit/common/error.h"
#include "twistfit/common/format.h"
#include "twistfit/model/torsion.h"

namespace twistfit::analysis {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr const char* kBase[4] = {"mu", "G", "eta", "a"};

// One test's loading branch, ready for the model.
struct Branch {
  TorsionFitResult::Branch info;
  std::vector<double> dbeta, torque, omega, P;
  std::vector<double> inv_P;  // 1/P, formed once: the residuals are evaluated many times
};

Branch SelectBranch(const TorsionTest& t) {
  const std::size_t n = t.beta_rad.size();
  std::vector<std::size_t> ok;  // points with every channel finite
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(t.beta_rad[i]) && std::isfinite(t.torque_Nm[i]) && std::isfinite(t.P_N[i]) &&
        (t.omega_rad_s.empty() || std::isfinite(t.omega_rad_s[i])))
      ok.push_back(i);
  if (ok.size() < 5)
    throw UsageError(t.source + ": fewer than 5 points with twist, torque and normal force");
  // The first monotone run of beta: it ends where beta retreats from its running extreme by more
  // than 2 % of the distance covered (so that noise on the angle does not end it).
  const double b0 = t.beta_rad[ok[0]];
  std::size_t ext = 0;  // position in ok of the running extreme
  int dir = 0;
  for (std::size_t k = 1; k < ok.size(); ++k) {
    const double d = t.beta_rad[ok[k]] - b0;
    if (dir == 0) {
      if (d != 0) dir = d > 0 ? 1 : -1, ext = k;
      continue;
    }
    const double span = std::fabs(t.beta_rad[ok[ext]] - b0);
    if (dir * (t.beta_rad[ok[k]] - t.beta_rad[ok[ext]]) > 0) {
      ext = k;
    } else if (dir * (t.beta_rad[ok[ext]] - t.beta_rad[ok[k]]) > 0.02 * span) {
      break;
    }
  }
  Branch br;
  for (auto* v : {&br.dbeta, &br.torque, &br.omega, &br.P, &br.inv_P}) v->reserve(ext + 1);
  br.info.first = ok[0];
  br.info.last = ok[ext];
  br.info.beta0 = b0;
  br.info.torque0 = t.torque_Nm[ok[0]];
  double range = 0;
  for (std::size_t k = 0; k <= ext; ++k) {
    const std::size_t i = ok[k];
    br.dbeta.push_back(t.beta_rad[i] - b0);
    br.torque.push_back(t.torque_Nm[i]);
    br.omega.push_back(t.omega_rad_s.empty() ? 0.0 : t.omega_rad_s[i]);
    br.P.push_back(t.P_N[i]);
    range = std::max(range, std::fabs(t.torque_Nm[i] - br.info.torque0));
  }
  // A turning point: a sizeable moment at the first point with the branch heading towards the
  // opposite sign. A virgin loading starts near zero, or with the viscous jump M_v(0), which has
  // the sign of the motion.
  const double travel = br.torque.back() - br.info.torque0;
  const bool towards_opposite = travel * br.info.torque0 < 0;
  br.info.kind = std::fabs(br.info.torque0) >= 0.05 * range && towards_opposite ? "masing" : "virgin";
  if (br.info.kind == "virgin") br.info.torque0 = 0;
  if (br.dbeta.size() < 5) throw UsageError(t.source + ": the loading branch has fewer than 5 points");
  for (const double P : br.P) br.inv_P.push_back(1 / P);
  return br;
}

// The physical parameter vector of one test from the engine's vector.
struct Layout {
  std::vector<std::string> names;  // engine parameters
  int index[4][64];                // [base][test] -> engine index, -1 = not a parameter (a under Hertz)
  int torque0[64];                 // [test] -> engine index of M* (Masing branches), else -1
};

// a = (3 P R/(4 E*))^(1/3), E* given or E* = 2 G/(1 - nu) (see the header).
double HertzRadius(const HertzTie& h, double P, double G) {
  return h.Estar > 0 ? std::cbrt(3 * P * h.R / (4 * h.Estar)) : std::cbrt(3 * P * h.R * (1 - h.nu) / (8 * G));
}

// The residuals and Jacobian of all tests. Points go in chunks of kChunk: the dimensionless
// twists of a chunk are formed first and the master curve is evaluated in one batch call (the
// `fast` evaluator's batch path pipelines); the moment and its gradient (torsion.h,
// MomentGradient) follow inline. The chunk's scratch lives on the stack (4.5 kB per 128 points):
// no heap traffic per evaluation, and it stays in L1.
struct Evaluation {
  static constexpr std::size_t kChunk = 128;
  const std::vector<Branch>* branches;
  const Layout* layout;
  std::optional<HertzTie> hertz;
  model::Evaluator ev;

  // J: column-major, leading dimension `rows` (the engine's Model contract).
  bool Eval(const double* th, double* r, double* J, std::size_t rows) const {
    std::size_t row = 0;
    for (std::size_t t = 0; t < branches->size(); ++t) {
      const Branch& b = (*branches)[t];
      int idx[4];
      double v[4];
      for (int k = 0; k < 4; ++k) {
        idx[k] = layout->index[k][t];
        v[k] = idx[k] >= 0 ? th[idx[k]] : 0;
      }
      const int i0 = layout->torque0[t];
      const double M0 = i0 >= 0 ? th[i0] : 0.0;
      const double fac = b.info.kind == "masing" ? 2.0 : 1.0;  // Masing: the loading curve with 2 mu
      const double mu = fac * v[0], G = v[1], eta = v[2];
      const std::size_t n = b.dbeta.size();
      const double inv_mu = 1 / mu, inv_G = 1 / G;
      const bool a_of_G = hertz && hertz->Estar <= 0;
      model::Params pm{mu, G, eta, 0};
      double x[kChunk], a[kChunk];
      model::MasterPoint mp[kChunk];
      for (std::size_t c0 = 0; c0 < n; c0 += kChunk) {
        const std::size_t len = std::min(kChunk, n - c0);
        for (std::size_t q = 0; q < len; ++q) {
          const std::size_t i = c0 + q;
          a[q] = hertz ? HertzRadius(*hertz, b.P[i], G) : v[3];
          x[q] = (G * a[q]) * (a[q] * b.dbeta[i]) * (inv_mu * b.inv_P[i]);
        }
        model::EvaluateMaster(ev, std::span<const double>(x, len), std::span<model::MasterPoint>(mp, len));
        for (std::size_t q = 0; q < len; ++q, ++row) {
          const std::size_t i = c0 + q;
          pm.a = a[q];
          model::MomentGradient g;
          const model::Moment m = model::MomentFromMaster(pm, b.P[i], x[q], b.omega[i], mp[q], J ? &g : nullptr);
          const double pred = M0 + m.total;
          if (!std::isfinite(pred)) return false;
          r[row] = b.torque[i] - pred;
          if (!J) continue;
          double d[4] = {fac * g.d_mu, g.d_G, g.d_eta, g.d_a};
          if (a_of_G) d[1] -= d[3] * a[q] * inv_G / 3;  // a = a(G): da/dG = -a/(3G)
          for (int k = 0; k < 4; ++k)
            if (idx[k] >= 0) J[idx[k] * rows + row] = -d[k];
          if (i0 >= 0) J[i0 * rows + row] = -1;
        }
      }
    }
    return true;
  }
};

// Lack of fit and parameters at bounds (lack_of_fit.h): an `ok` that the numbers do not
// support becomes poor_fit / at_bound, with the reason in the warnings.
void JudgeFit(const std::vector<Branch>& branches, TorsionFitResult& out) {
  const fit::FitResult& c = out.core;
  if (c.residuals.size() == static_cast<std::size_t>(c.n) && c.n > 0) {
    std::vector<BranchSeries> series;
    double sst = 0;
    for (const auto& b : branches) {
      series.push_back({b.dbeta.data(), b.torque.data(), b.dbeta.size()});
      double mean = 0;
      for (const double y : b.torque) mean += y;
      mean /= static_cast<double>(b.torque.size());
      for (const double y : b.torque) sst += (y - mean) * (y - mean);
    }
    out.lack_of_fit = CheckLackOfFit(series, c.residuals, c.sse, c.dof, c.p, sst,
                                     c.residual_diagnostics.lag1_autocorrelation);
    for (const auto& w : out.lack_of_fit.warnings) out.warnings.push_back(w);
    if (out.status == "ok" && (out.lack_of_fit.misfit || out.lack_of_fit.no_signal)) out.status = "poor_fit";
  }
  // A parameter at a bound is an answer the data did not give (the bound did), except eta at
  // its default lower bound: eta = 0 is a physical limit and its one-sided interval is honest.
  for (const auto& p : c.parameters) {
    if (p.status != fit::ParameterStatus::kAtBound) continue;
    const std::string base = p.name.substr(0, p.name.find('_'));
    if (base == "eta" && p.bound == fit::BoundSide::kLower && p.value <= DefaultBounds("eta").lower * (1 + 1e-9)) continue;
    if (out.status == "ok") out.status = "at_bound";
  }
}

struct Starts {
  double mu, G, eta, a;
};

// Start values from the data: the plateau gives mu a, the initial slope G a^3, the torque at the
// start of the branch (the viscous jump) eta.
Starts DataStarts(const Branch& b, double a_ref, const std::optional<HertzTie>& hertz) {
  const double fac = b.info.kind == "masing" ? 2.0 : 1.0;
  double plateau = 0, Pm = 0;
  for (std::size_t i = 0; i < b.torque.size(); ++i) {
    plateau = std::max(plateau, std::fabs(b.torque[i] - b.info.torque0));
    Pm += b.P[i];
  }
  Pm /= static_cast<double>(b.P.size());
  plateau /= fac;
  // Initial slope and intercept: least squares over the points below 30 % of the plateau.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0;
  for (std::size_t i = 0; i < b.torque.size(); ++i) {
    const double y = std::fabs(b.torque[i] - b.info.torque0), x = std::fabs(b.dbeta[i]);
    if (y > 0.3 * fac * plateau && m >= 3) break;
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++m;
  }
  const double det = m * sxx - sx * sx;
  double slope = det > 0 ? (m * sxy - sx * sy) / det : 0;
  double intercept = m > 0 ? (sy - slope * sx) / m : 0;
  if (!(slope > 0)) slope = plateau / std::max(1e-12, std::fabs(b.dbeta.back()));
  double wbar = 0;
  for (const double w : b.omega) wbar += std::fabs(w);
  wbar /= static_cast<double>(b.omega.size());
  Starts s;
  s.a = a_ref;
  s.mu = 16 * plateau / (3 * kPi * Pm * s.a);
  s.G = 3 * slope / (16 * s.a * s.a * s.a);
  if (hertz) {  // a depends on G: iterate the two relations a few times
    for (int it = 0; it < 20; ++it) {
      s.a = HertzRadius(*hertz, Pm, s.G);
      s.G = 3 * slope / (16 * s.a * s.a * s.a);
      s.mu = 16 * plateau / (3 * kPi * Pm * s.a);
    }
  }
  const double tau = wbar > 0 && intercept > 0 ? intercept / (wbar * slope) : 1e-3;
  s.eta = s.G * std::clamp(tau, 1e-6, 1e3);
  return s;
}

double Clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

struct Attempt {
  fit::FitResult res;
  Layout layout;
};

}  // namespace

const char* ToString(ModelChoice m) {
  switch (m) {
    case ModelChoice::kAuto: return "auto";
    case ModelChoice::kElastic: return "elastic";
    case ModelChoice::kViscoelastic: return "viscoelastic";
  }
  return "auto";
}

std::optional<ModelChoice> ModelChoiceFromString(const std::string& s) {
  for (const ModelChoice m : {ModelChoice::kAuto, ModelChoice::kElastic, ModelChoice::kViscoelastic})
    if (s == ToString(m)) return m;
  return std::nullopt;
}

Bounds DefaultBounds(const std::string& name) {
  if (name == "mu") return {1e-3, 5};
  if (name == "G") return {1e2, 1e11};
  if (name == "eta") return {1e-6, 1e9};
  return {1e-5, 0.2};  // a
}

TorsionFitResult FitTorsion(const std::vector<TorsionTest>& tests, const TorsionFitOptions& o) {
  if (tests.empty()) throw UsageError("no test to fit");
  if (tests.size() > 64) throw UsageError("at most 64 tests can be fitted jointly");
  const bool a_given = o.a.fixed || o.a_prior_mean;
  if (o.hertz && (a_given || o.a.start || o.a_min))
    throw UsageError("--hertz ties a to the load: do not give --a, --a-sd or --a-bounds with it");
  if (o.a_prior_sd && !o.a_prior_mean) throw UsageError("--a-sd needs --a (the measured contact radius)");
  std::vector<Branch> branches;
  for (const auto& t : tests) branches.push_back(SelectBranch(t));
  {  // a user's start must lie within the bounds that apply (given or physical defaults)
    const ParameterSetting* given[4] = {&o.mu, &o.G, &o.eta, &o.a};
    for (int k = 0; k < 4; ++k) {
      if (!given[k]->start) continue;
      const Bounds d = DefaultBounds(kBase[k]);
      const double lo = given[k]->lower.value_or(d.lower), hi = given[k]->upper.value_or(d.upper);
      if (!(*given[k]->start >= lo && *given[k]->start <= hi))
        throw UsageError(std::string("parameter '") + kBase[k] + "': start " + FormatDouble(*given[k]->start) +
                         " is outside its bounds [" + FormatDouble(lo) + ", " + FormatDouble(hi) + "]");
    }
  }

  const ParameterSetting* set[4] = {&o.mu, &o.G, &o.eta, &o.a};
  const bool a_identifiable = a_given || o.hertz.has_value() || o.a.fixed;
  const double a_ref = o.a_prior_mean ? *o.a_prior_mean
                       : o.a.fixed   ? *o.a.fixed
                       : o.a.start   ? *o.a.start
                       : o.a_min && o.a_max ? std::sqrt(*o.a_min * *o.a_max)
                                            : 5e-3;
  double max_omega = 0;
  for (const auto& b : branches)
    for (const double w : b.omega) max_omega = std::max(max_omega, std::fabs(w));
  const bool static_ramp = max_omega == 0;

  TorsionFitResult out;
  for (const auto& b : branches) {
    out.branches.push_back(b.info);
    out.points_per_test.push_back(b.dbeta.size());
  }

  // The default physical bounds are enforced by a second solve only when the first, on the
  // open log scale, leaves them (or fails): finite bounds make Ceres add a projected line
  // search with an extra Jacobian per iteration (least_squares.h).
  auto run_once = [&](bool viscous, model::Evaluator ev, bool default_bounds) {
    Attempt at;
    Layout& L = at.layout;
    std::vector<fit::ParameterSpec> specs;
    const Starts st = DataStarts(branches[0], a_ref, o.hertz);
    const double start_of[4] = {st.mu, st.G, st.eta, st.a};
    for (int k = 0; k < 4; ++k) {
      const std::string base = kBase[k];
      const bool per = std::find(o.per_test.begin(), o.per_test.end(), base) != o.per_test.end();
      for (std::size_t t = 0; t < tests.size(); ++t) L.index[k][t] = -1;
      if (k == 3 && o.hertz) continue;
      const int copies = per ? static_cast<int>(tests.size()) : 1;
      for (int c = 0; c < copies; ++c) {
        fit::ParameterSpec s;
        s.name = per ? base + "_" + std::to_string(c + 1) : base;
        const Bounds d = DefaultBounds(base);
        s.lower = set[k]->lower.value_or(default_bounds ? d.lower : 0.0);
        s.upper = set[k]->upper.value_or(default_bounds ? d.upper : fit::kInf);
        s.transform = fit::Transform::kLog;
        double start = set[k]->start.value_or(start_of[k]);
        if (per && !set[k]->start) {  // each test's own data start
          const Starts sc = DataStarts(branches[c], a_ref, o.hertz);
          const double own[4] = {sc.mu, sc.G, sc.eta, sc.a};
          start = own[k];
        }
        if (set[k]->fixed) {
          s.fixed = true;
          start = *set[k]->fixed;
        }
        if (k == 2 && !viscous) {
          s.fixed = true;
          s.transform = fit::Transform::kLinear;
          s.lower = 0;
          start = 0;
        }
        if (k == 3) {
          if (o.a_prior_mean) {
            start = *o.a_prior_mean;
            if (o.a_prior_sd) s.prior = fit::GaussianPrior{*o.a_prior_mean, *o.a_prior_sd};
            else s.fixed = true;  // --a without --a-sd: a measured radius taken as exact
          } else if (!a_identifiable) {
            s.fixed = true;  // fitted at a_ref; see the header (not identifiable)
            start = a_ref;
          }
          if (o.a_min) s.lower = *o.a_min;
          if (o.a_max) s.upper = *o.a_max;
        }
        // Data starts are pulled inside the physical bounds; a user's start outside the bounds
        // is the engine's error to report (it names the parameter, the start and the bounds).
        if (!s.fixed && !set[k]->start) start = Clamp(start, set[k]->lower.value_or(d.lower), set[k]->upper.value_or(d.upper));
        s.start = start;
        const int idx = static_cast<int>(specs.size());
        specs.push_back(s);
        for (std::size_t t = 0; t < tests.size(); ++t)
          if (!per || static_cast<int>(t) == c) L.index[k][t] = idx;
      }
    }
    // M* of every Masing branch is a nuisance parameter (the elastic moment at the turning
    // point): taking it from the first, noisy point would bias the fit.
    for (std::size_t t = 0; t < tests.size(); ++t) {
      L.torque0[t] = -1;
      if (branches[t].info.kind != "masing") continue;
      fit::ParameterSpec s;
      s.name = tests.size() > 1 ? "torque0_" + std::to_string(t + 1) : "torque0";
      s.start = branches[t].info.torque0;
      s.scale = std::max(std::fabs(s.start), 1e-300);
      L.torque0[t] = static_cast<int>(specs.size());
      specs.push_back(s);
    }
    for (const auto& s : specs) L.names.push_back(s.name);
    fit::Problem prob;
    prob.parameters = specs;
    int n = 0;
    for (const auto& b : branches) {
      if (n > 0) prob.segment_starts.push_back(n);
      n += static_cast<int>(b.dbeta.size());
      for (const double y : b.torque) prob.observations.push_back(y);
    }
    const int np = static_cast<int>(specs.size());
    prob.model.num_params = np;
    prob.model.num_residuals = n;
    prob.model.eval = [eval = Evaluation{&branches, &at.layout, o.hertz, ev}, n](const double* th, double* r,
                                                                                double* J) {
      return eval.Eval(th, r, J, static_cast<std::size_t>(n));
    };
    // Fixed user values outside the bounds are the engine's to report.
    at.res = fit::Fit(prob, o.engine);
    return at;
  };
  auto run = [&](bool viscous, model::Evaluator ev) {
    Attempt at = run_once(viscous, ev, false);
    bool inside = at.res.usable();
    for (std::size_t j = 0; inside && j < at.res.parameters.size(); ++j) {
      const std::string& name = at.res.parameters[j].name;
      const std::string base = name.substr(0, name.find('_'));
      if (base == "torque0") continue;
      const Bounds d = DefaultBounds(base);
      const double v = at.res.parameters[j].value;
      inside = at.res.parameters[j].status == fit::ParameterStatus::kFixed || (v >= d.lower && v <= d.upper);
    }
    if (inside || at.res.status == fit::FitStatus::kInvalidProblem) return at;
    return run_once(viscous, ev, true);
  };

  const model::Evaluator ev = o.evaluator.value_or(model::Evaluator::kFast);
  Attempt chosen;
  if (o.model == ModelChoice::kElastic || (o.model == ModelChoice::kAuto && static_ramp)) {
    chosen = run(false, ev);
    out.model_name = "elastic";
    out.model_reason = o.model == ModelChoice::kElastic
                           ? "forced by --model elastic"
                           : "static ramp (omega = 0 at every point): eta is not determined";
    if (static_ramp && o.model == ModelChoice::kAuto)
      out.warnings.push_back("eta is not determined: the twist rate is zero at every point (static ramp)");
  } else if (o.model == ModelChoice::kViscoelastic) {
    chosen = run(true, ev);
    out.model_name = "viscoelastic";
    out.model_reason = "forced by --model viscoelastic";
  } else {
    Attempt el = run(false, ev), ve = run(true, ev);
    const bool ve_ok = ve.res.usable() || ve.res.status == fit::FitStatus::kNotIdentifiable;
    const double d = el.res.aicc && ve.res.aicc ? *el.res.aicc - *ve.res.aicc : 0;
    if (ve_ok && el.res.aicc && ve.res.aicc && d > 2) {
      chosen = std::move(ve);
      out.model_name = "viscoelastic";
      out.model_reason = "AICc lower by " + FormatDouble(std::round(d * 100) / 100) +
                         " than the elastic model (> 2): the viscous term is supported by the data";
    } else {
      chosen = std::move(el);
      out.model_name = "elastic";
      out.model_reason = el.res.aicc && ve.res.aicc
                             ? "the viscoelastic model changes AICc by " + FormatDouble(-std::round(d * 100) / 100) +
                                   " (a decrease of more than 2 is needed): the simpler elastic model explains the data"
                             : "the viscoelastic fit did not converge";
    }
  }
  out.evaluator = ev;

  // The series where it is as good as the exact curve (only when the user did not choose).
  auto predictions = [&](const Attempt& at, model::Evaluator e) {
    Evaluation eval{&branches, &at.layout, o.hertz, e};
    std::vector<double> r(static_cast<std::size_t>(at.res.n));
    std::vector<double> th;
    for (const auto& p : at.res.parameters) th.push_back(p.value);
    eval.Eval(th.data(), r.data(), nullptr, r.size());
    return r;
  };
  if (!o.evaluator && chosen.res.usable()) {
    // x <= 33/128 everywhere <=> the series' stick radius exists; only then compare the curves.
    bool valid = true;
    for (std::size_t t = 0; t < branches.size() && valid; ++t) {
      const auto& b = branches[t];
      auto val = [&](int k) { const int i = chosen.layout.index[k][t]; return i >= 0 ? chosen.res.parameters[i].value : 0.0; };
      model::Params p{val(0), val(1), val(2), val(3)};
      for (std::size_t i = 0; i < b.dbeta.size() && valid; ++i) {
        if (o.hertz) p.a = HertzRadius(*o.hertz, b.P[i], p.G);
        const double x = std::fabs(model::DimensionlessTwist(p, b.P[i], b.dbeta[i])) / (b.info.kind == "masing" ? 2 : 1);
        valid = x <= model::kSeriesValidMaxX;
      }
    }
    double dev = 0;
    if (valid) {
      const auto rf = predictions(chosen, model::Evaluator::kFast);
      const auto rs = predictions(chosen, model::Evaluator::kSeries);
      for (std::size_t i = 0; i < rf.size(); ++i) dev = std::max(dev, std::fabs(rf[i] - rs[i]));
    }
    if (valid && dev < 0.1 * chosen.res.sigma) {
      Attempt s = run(out.model_name == "viscoelastic", model::Evaluator::kSeries);
      if (s.res.usable()) {
        chosen = std::move(s);
        out.evaluator = model::Evaluator::kSeries;
        out.model_reason += "; the two-term series deviates from the exact curve by at most " + FormatDouble(dev) +
                            " N.m (< sigma/10) and every point is within its validity: series used";
      }
    } else {
      out.model_reason += valid ? "; exact curve (fast evaluator): the two-term series would deviate by " +
                                      FormatDouble(dev) + " N.m (>= sigma/10)"
                                : "; exact curve (fast evaluator): the data go beyond the series' validity (x > 33/128)";
    }
  }

  out.core = chosen.res;  // a copy: `chosen` is still used below
  out.status = fit::ToString(out.core.status);
  if (out.core.status == fit::FitStatus::kInvalidProblem) out.status = "invalid";
  for (const auto& w : out.core.warnings) out.warnings.push_back(w);
  // Nothing was solved: no parameters to derive anything from.
  if (out.core.parameters.size() != chosen.layout.names.size()) {
    if (out.status == "ok") out.status = "invalid";
    return out;
  }

  // Fitted curve for plots: observation minus residual (the engine keeps the residuals).
  {
    const bool kept = out.core.residuals.size() == static_cast<std::size_t>(out.core.n);
    const std::vector<double> recomputed = kept ? std::vector<double>{} : predictions(chosen, out.evaluator);
    const std::vector<double>& r = kept ? out.core.residuals : recomputed;
    for (auto* v : {&out.fitted_beta, &out.fitted_torque, &out.fitted}) v->reserve(r.size());
    std::size_t row = 0;
    for (const auto& b : branches)
      for (std::size_t i = 0; i < b.dbeta.size(); ++i, ++row) {
        out.fitted_beta.push_back(b.dbeta[i] + b.info.beta0);
        out.fitted_torque.push_back(b.torque[i]);
        out.fitted.push_back(b.torque[i] - r[row]);
      }
  }

  // Derived quantities by the delta method (central differences of closed forms).
  double Pm = 0;
  std::size_t np_total = 0;
  for (const auto& b : branches)
    for (const double P : b.P) Pm += P, ++np_total;
  Pm /= static_cast<double>(np_total);
  const int npar = static_cast<int>(out.core.parameters.size());
  std::vector<double> theta(npar);
  for (int j = 0; j < npar; ++j) theta[j] = out.core.parameters[j].value;
  auto a_of = [&](const std::vector<double>& th) {
    const int ia = chosen.layout.index[3][0], iG = chosen.layout.index[1][0];
    return o.hertz ? HertzRadius(*o.hertz, Pm, th[iG]) : th[ia];
  };
  auto derived = [&](int which, const std::vector<double>& th) {
    const double mu = th[chosen.layout.index[0][0]], G = th[chosen.layout.index[1][0]];
    const double eta = th[chosen.layout.index[2][0]], a = a_of(th);
    switch (which) {
      case 0: return model::FullSlipTorque(mu, Pm, a);
      case 1: return model::InitialStiffness(G, a);
      default: return eta / G;
    }
  };
  const bool have_cov = static_cast<int>(out.core.covariance.size()) == npar * npar;
  // The degrees of freedom the parameters' Wald intervals use: under the AR(1) correction they
  // are floor(n_eff) - p (least_squares.h), else n - p.
  int dof = out.core.dof;
  if (out.core.residual_diagnostics.correction == "effective_sample_size")
    dof = static_cast<int>(std::floor(out.core.residual_diagnostics.effective_n)) - out.core.p;
  const double tq = fit::StudentTQuantile(0.5 + out.core.confidence_level / 2, std::max(1, dof));
  DerivedQuantity* dq[3] = {&out.torque_max, &out.stiffness0, &out.time_constant};
  for (int w = 0; w < 3; ++w) {
    DerivedQuantity& q = *dq[w];
    q.value = derived(w, theta);
    if (w == 2 && out.model_name == "elastic") {
      q.note = "elastic model: eta = 0";
      continue;
    }
    if (!have_cov || (!out.core.usable() && out.core.status != fit::FitStatus::kNotIdentifiable)) {
      q.note = "no covariance: " + out.core.message;
      continue;
    }
    std::vector<double> grad(npar, 0.0);
    std::string at_bound;
    for (int j = 0; j < npar; ++j) {
      if (out.core.parameters[j].status == fit::ParameterStatus::kFixed) continue;
      auto hi = theta, lo = theta;
      const double h = 1e-6 * std::fabs(theta[j]);
      hi[j] += h, lo[j] -= h;
      grad[j] = (derived(w, hi) - derived(w, lo)) / (2 * h);
      if (grad[j] != 0 && out.core.parameters[j].status == fit::ParameterStatus::kAtBound)
        at_bound = out.core.parameters[j].name;
    }
    if (!at_bound.empty()) {
      // Its covariance row is zero, so a delta-method interval would ignore the uncertainty that
      // matters most. Map that parameter's own (one-sided) interval through the quantity instead,
      // the other parameters at their estimates.
      int jb = -1;
      for (int j = 0; j < npar; ++j)
        if (out.core.parameters[j].name == at_bound) jb = j;
      const auto& pb = out.core.parameters[jb];
      if (pb.ci) {
        auto lo = theta, hi = theta;
        lo[jb] = pb.ci->lower, hi[jb] = pb.ci->upper;
        const double a = derived(w, lo), b = derived(w, hi);
        q.ci = fit::Interval{std::min(a, b), std::max(a, b), true};
        q.note = at_bound + " is at its bound: interval mapped from its one-sided interval, the other parameters at their estimates";
      } else {
        q.note = "depends on " + at_bound + ", which is at its bound and has no interval";
      }
      continue;
    }
    double var = 0;
    for (int i = 0; i < npar; ++i)
      for (int j = 0; j < npar; ++j) var += grad[i] * out.core.covariance[i * npar + j] * grad[j];
    if (var > 0 && std::isfinite(var)) {
      // Delta method, symmetric: eta enters the model linearly, so tau = eta/G is close to
      // normal even when poorly determined (a log-scale interval under-covered there: coverage
      // study). The quantities are positive: a lower end below 0 is cut at 0 and flagged.
      q.standard_error = std::sqrt(var);
      q.ci = fit::Interval{q.value - tq * *q.standard_error, q.value + tq * *q.standard_error, false};
      if (q.ci->lower < 0) {
        q.ci->lower = 0;
        q.ci->one_sided = true;
        q.note = "lower end cut at 0 (the quantity is positive)";
      }
    } else {
      q.note = "not determined by the data (zero variance direction)";
    }
  }

  JudgeFit(branches, out);

  // Not identifiable: mu, G, eta are known only along the family (mu/l, G/l^3, eta/l^3, l a).
  if (!a_identifiable && out.core.status != fit::FitStatus::kInvalidProblem &&
      out.core.status != fit::FitStatus::kEvaluationFailed) {
    out.a_reference = a_ref;
    if (out.core.status == fit::FitStatus::kOk) out.status = "not_identifiable";
    out.warnings.push_back(
        "mu, G and eta are not identifiable from this data: only mu*a (torque_max), G*a^3 (stiffness0) and "
        "eta/G (time_constant) are determined. Give the contact radius: a measured value (--a 5.6mm, with its "
        "uncertainty --a-sd 0.3mm), a range (--a-bounds 4mm:7mm) or Hertz (--hertz R=35mm,nu=0.3). The fit was "
        "made at a = " + FormatDouble(a_ref) + " m.");
    if (o.a_min && o.a_max) {
      const double lo = *o.a_min, hi = *o.a_max;
      const double mu = theta[chosen.layout.index[0][0]], G = theta[chosen.layout.index[1][0]];
      const double eta = theta[chosen.layout.index[2][0]];
      auto cube = [](double v) { return v * v * v; };
      out.ranges.push_back({"mu", mu * a_ref / hi, mu * a_ref / lo});
      out.ranges.push_back({"G", G * cube(a_ref / hi), G * cube(a_ref / lo)});
      if (out.model_name == "viscoelastic") out.ranges.push_back({"eta", eta * cube(a_ref / hi), eta * cube(a_ref / lo)});
      out.ranges.push_back({"a", lo, hi});
    }
  }
  return out;
}

}  // namespace twistfit::analysis
