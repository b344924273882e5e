// The friction coefficient from the full-slip torque (contract and method: slip.h).
#include "twistfit/analysis/slip.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "twistfit/analysis/slip_internal.h"
#include "twistfit/common/error.h"
#include "twistfit/common/format.h"
#include "twistfit/fit/least_squares.h"
#include "twistfit/model/hertz.h"
#include "twistfit/model/master_curve.h"
#include "twistfit/model/torsion.h"

namespace twistfit::analysis {
namespace {

using slip::Model;
using slip::Median;
using slip::Noise;

// A value with its interval: value -/+ t_{dof,(1+level)/2} sd (normal quantile for dof > 1e6).
SlipValue WithInterval(double value, double sd, double dof, double level) {
  SlipValue v;
  v.value = value, v.sd = sd, v.dof = dof;
  if (sd > 0 && std::isfinite(sd)) {
    const double t = fit::StudentTQuantile(0.5 * (1 + level), std::min(dof, 1e6));
    v.lo = value - t * sd, v.hi = value + t * sd;
    v.has_interval = std::isfinite(v.lo) && std::isfinite(v.hi);
  }
  return v;
}

// Welch-Satterthwaite: parts are (standard uncertainty, dof).
struct Part {
  double u, dof;
};
double CombinedDof(const std::vector<Part>& parts) {
  double num = 0, den = 0;
  for (const auto& p : parts) {
    num += p.u * p.u;
    if (p.dof < 1e299) den += std::pow(p.u, 4) / p.dof;
  }
  return den > 0 ? num * num / den : 1e300;
}
double Quadrature(const std::vector<Part>& parts) {
  double s = 0;
  for (const auto& p : parts) s += p.u * p.u;
  return std::sqrt(s);
}

// A test's points on its loading branch, mirrored to a positive twist, the offset removed.
struct Prepared {
  std::vector<std::size_t> idx;  // indices into the test's arrays
  std::vector<double> u, m, P;   // twist from the start of motion [rad], torque [N.m], P [N] (signed)
  std::vector<char> contact;     // |P| >= kContactFraction * P_ref
  std::vector<double> offset_resid;  // torque - offset at the offset's points
  double P_ref = 0;              // median |P| of the test
  std::size_t h = 2;             // half-width of the moving median
};

std::string Where(const TorsionTest& t) { return t.source.empty() ? std::string("test") : t.source; }

void CheckTest(const TorsionTest& t) {
  const Location loc{Where(t), 0, 0};
  if (t.torque_Nm.empty()) throw InputError(loc, "expected a torque channel, found none; name it with --torque-column");
  if (t.beta_rad.empty()) throw InputError(loc, "expected a twist-angle channel, found none; name it with --angle-column");
  if (t.P_N.empty()) throw InputError(loc, "expected a normal-force channel, found none; give the load with --P (e.g. --P 20N)");
  if (t.torque_Nm.size() != t.beta_rad.size() || t.P_N.size() != t.beta_rad.size())
    throw InputError(loc, "expected twist, torque and normal force of equal length");
}

// The torque zero offset (slip.h) from the points at rest before the twist starts and the
// unloaded points at either end; `finite` lists usable indices. Returns the position in
// `finite` where the loading branch starts.
std::size_t EstimateOffset(const TorsionTest& t, const std::vector<std::size_t>& finite, double range, double P_ref,
                           const SlipOptions& o, SlipRepeat& r, std::vector<double>& resid) {
  const std::size_t nf = finite.size();
  const double b0 = t.beta_rad[finite[0]], tol = 1e-4 * range;
  std::size_t rest = 0;
  while (rest < nf && std::abs(t.beta_rad[finite[rest]] - b0) <= tol) ++rest;
  const std::size_t motion = rest - 1;  // the last point before the twist moves: u = 0
  auto unloaded = [&](std::size_t k) { return !o.P_from_option && std::abs(t.P_N[finite[k]]) < slip::kContactFraction * P_ref; };
  std::size_t lead = 0, trail = 0;
  while (lead < nf && unloaded(lead)) ++lead;
  while (trail < nf - lead && unloaded(nf - 1 - trail)) ++trail;
  const std::size_t start = std::max(motion, lead);
  if (o.torque_offset) {
    r.torque_offset = SlipValue{*o.torque_offset};
    r.torque_offset_source = "option";
    return start;
  }
  std::vector<double> v;
  const std::size_t head = std::max(rest > 0 ? rest - 1 : 0, lead);
  for (std::size_t k = 0; k < head; ++k) v.push_back(t.torque_Nm[finite[k]]);
  for (std::size_t k = nf - trail; k < nf; ++k) v.push_back(t.torque_Nm[finite[k]]);
  std::string src;
  if (rest > 1 && rest - 1 >= 3) src = "rest_start";
  if (lead >= 3) src += std::string(src.empty() ? "" : "+") + "unloaded_start";
  if (trail >= 3) src += std::string(src.empty() ? "" : "+") + "unloaded_end";
  if (v.size() < 3 || src.empty()) {
    r.torque_offset = SlipValue{};
    r.torque_offset_source = "none";
    r.warnings.push_back("torque zero offset not estimated (no rest before the twist and no unloaded points): assumed 0; "
                         "it enters mu one to one (give it with --torque-offset)");
    return start;
  }
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  resid.resize(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) resid[k] = v[k] - mean;
  const Noise nz = slip::SerialNoise(resid, 1);
  r.torque_offset = SlipValue{mean, nz.se_mean, nz.dof};
  r.torque_offset_source = src;
  r.torque_offset_points = v.size();
  return start;
}

// Finite points, the offset, the direction and the loading branch of one test.
Prepared Prepare(const TorsionTest& t, const SlipOptions& o, SlipRepeat& r) {
  CheckTest(t);
  std::vector<std::size_t> finite;
  for (std::size_t i = 0; i < t.beta_rad.size(); ++i)
    if (std::isfinite(t.beta_rad[i]) && std::isfinite(t.torque_Nm[i]) && std::isfinite(t.P_N[i])) finite.push_back(i);
  if (finite.size() < 5)
    throw InputError({Where(t), 0, 0}, "expected at least 5 points with twist, torque and normal force, found " +
                                           std::to_string(finite.size()));
  double range = 0, far = t.beta_rad[finite[0]];
  std::vector<double> absP;
  for (std::size_t i : finite) {
    const double d = t.beta_rad[i] - t.beta_rad[finite[0]];
    if (std::abs(d) > range) range = std::abs(d), far = t.beta_rad[i];
    absP.push_back(std::abs(t.P_N[i]));
  }
  Prepared p;
  p.P_ref = Median(absP);
  if (!(p.P_ref > 0)) throw InputError({Where(t), 0, 0}, "the normal force is zero: expected a loaded contact (or give --P)");
  if (!(range > 0)) throw InputError({Where(t), 0, 0}, "the twist angle never changes: expected a twist ramp");
  r.sign = far >= t.beta_rad[finite[0]] ? 1 : -1;
  if (r.sign < 0) r.warnings.push_back("the twist is negative: twist and torque are mirrored (values reported as magnitudes)");
  const std::size_t start = EstimateOffset(t, finite, range, p.P_ref, o, r, p.offset_resid);
  const double s = r.sign, b0 = s * t.beta_rad[finite[start]], off = r.torque_offset.value;
  const double tol_rev = 1e-3 * range;
  double runmax = b0;
  std::size_t end = start;
  for (std::size_t k = start; k < finite.size(); ++k) {
    const double b = s * t.beta_rad[finite[k]];
    if (b < runmax - tol_rev) break;  // a reversal ends the loading branch
    if (b > runmax) runmax = b, end = k;
  }
  for (std::size_t k = start; k <= end; ++k) {
    const std::size_t i = finite[k];
    p.idx.push_back(i);
    p.u.push_back(s * t.beta_rad[i] - b0);
    p.m.push_back(s * (t.torque_Nm[i] - off));
    p.P.push_back(t.P_N[i]);
    p.contact.push_back(o.P_from_option || std::abs(t.P_N[i]) >= slip::kContactFraction * p.P_ref);
  }
  p.h = std::clamp<std::size_t>(p.u.size() / 100, 2, 10);
  r.branch_first = p.idx.front(), r.branch_last = p.idx.back();
  return p;
}

// A window: positions in Prepared, the twist scale, the static peak.
struct Pick {
  std::vector<std::size_t> pos;
  double beta_s = 0;
  std::optional<std::size_t> peak;  // position of the peak before the plateau
  std::string why_not;              // non-empty: no full slip found
};

// The torque's peak before the plateau, when it stands out of the noise (slip.h, step 3):
// sets k.peak and returns the position where the moving median has settled back.
std::optional<std::size_t> FindPeak(const Prepared& p, const std::vector<double>& sm, double plateau, double se_sm,
                                    Pick& k) {
  k.peak.reset();
  std::size_t jp = 0;
  for (std::size_t j = 0; j < sm.size(); ++j)
    if (p.contact[j] && sm[j] > sm[jp]) jp = j;
  if (!(sm[jp] - plateau > std::max(5 * se_sm, 0.01 * plateau))) return std::nullopt;
  if (jp + p.h >= sm.size()) return std::nullopt;  // still rising at the end: not a peak
  // Settled: the moving median back within one of its standard deviations (or 0.2 %) of the
  // plateau; what is left of the decay then biases the window mean by far less than its noise.
  const double band = std::max(se_sm, 0.002 * plateau);
  std::size_t js = jp;
  while (js < sm.size() && sm[js] > plateau + band) ++js;
  if (js == sm.size()) {
    k.why_not = "the torque peaks at " + FormatSignificant(sm[jp], 4) + " N.m and has not settled to a plateau by the end of the branch";
    return std::nullopt;
  }
  k.peak = jp;
  return js;
}

// The window's plateau, corrected for the approach (slip.h).
double WindowPlateau(const Prepared& p, const Pick& k) {
  double sm_m = 0, sq = 0;
  std::vector<double> q(k.pos.size());
  for (std::size_t i = 0; i < k.pos.size(); ++i) {
    q[i] = k.beta_s > 0 ? slip::PlateauFraction(p.u[k.pos[i]] / k.beta_s) : 1.0;
    sm_m += p.m[k.pos[i]], sq += q[i];
  }
  return sm_m / sq;
}

// The plateau's first estimate (median torque of the last quarter of the twist) and the
// standard deviation of the moving median's noise there: residuals about a line (so that a
// decaying overshoot or a drift does not count as noise), inflated for AR(1) correlation.
double TailPlateau(const Prepared& p, double* se_sm) {
  std::vector<double> tail, u;
  const double umax = p.u.back();
  for (std::size_t j = 0; j < p.u.size(); ++j)
    if (p.contact[j] && p.u[j] >= 0.75 * umax) tail.push_back(p.m[j]), u.push_back(p.u[j]);
  *se_sm = 0;
  if (tail.size() >= 5) {
    const slip::Line line = slip::FitLine(u, tail);
    *se_sm = line.noise.sd * std::sqrt((1 + line.noise.rho) / (1 - line.noise.rho) / static_cast<double>(2 * p.h + 1));
  }
  return Median(tail);
}

Pick AutoWindow(const Prepared& p) {
  Pick k;
  const std::vector<double> sm = slip::MovingMedian(p.m, p.h);
  double se_sm = 0;
  double plateau = TailPlateau(p, &se_sm);
  if (!(plateau > 0)) {
    k.why_not = "the torque does not rise with the twist (median of the last quarter <= 0)";
    return k;
  }
  for (int it = 0; it < 3; ++it) {
    k.beta_s = slip::TwistScale(p.u, sm, plateau);
    if (!(k.beta_s > 0)) {
      k.why_not = "the torque never reaches half of its final level";
      return k;
    }
    double u_start = Model().x_window * k.beta_s;
    const auto settled = FindPeak(p, sm, plateau, se_sm, k);
    if (!k.why_not.empty()) return k;
    if (settled) u_start = std::max(u_start, p.u[*settled]);
    k.pos.clear();
    for (std::size_t j = 0; j < p.u.size(); ++j)
      if (p.contact[j] && p.u[j] >= u_start) k.pos.push_back(j);
    if (k.pos.size() < 5) {
      k.why_not = "only " + std::to_string(k.pos.size()) + " points lie beyond the start of full slip (twist " +
                  FormatSignificant(u_start, 4) + " rad from the start of motion, " + FormatSignificant(u_start / k.beta_s, 4) +
                  " twist scales; the branch ends at " + FormatSignificant(p.u.back() / k.beta_s, 4) + ")";
      return k;
    }
    plateau = WindowPlateau(p, k);
  }
  return k;
}

// --window LO:HI (the instrument's twist): the points of the loading branch in contact within it.
Pick GivenWindow(const TorsionTest& t, const Prepared& p, double lo, double hi) {
  Pick k;
  for (std::size_t j = 0; j < p.u.size(); ++j) {
    const double b = t.beta_rad[p.idx[j]];
    if (p.contact[j] && b >= lo && b <= hi) k.pos.push_back(j);
  }
  if (k.pos.size() < 5)
    throw InputError({Where(t), 0, 0}, "--window " + FormatSignificant(lo, 4) + ":" + FormatSignificant(hi, 4) + " rad: expected at least 5 points of the loading branch (in contact) in it, found " +
                                           std::to_string(k.pos.size()));
  const std::vector<double> sm = slip::MovingMedian(p.m, p.h);
  double se_sm = 0, plateau = 0;
  TailPlateau(p, &se_sm);
  for (std::size_t j : k.pos) plateau += p.m[j];
  plateau /= static_cast<double>(k.pos.size());
  if (plateau > 0) k.beta_s = slip::TwistScale(p.u, sm, plateau);
  plateau = WindowPlateau(p, k);
  Pick probe = k;
  FindPeak(p, sm, plateau, se_sm, probe);
  if (probe.peak && *probe.peak < k.pos.front()) k.peak = probe.peak;
  return k;
}

// Window report, slope test (full slip accepted?) and the sliding torque with its parts.
struct TorqueParts {
  Part noise{0, 1e300}, offset{0, 1e300}, correction{0, 1e300};
};

TorqueParts MeasureWindow(const TorsionTest& t, const Prepared& p, const Pick& k, const SlipOptions& o,
                          SlipRepeat& r) {
  const std::size_t n = k.pos.size();
  std::vector<double> u(n), m(n);
  double sum_m = 0;
  for (std::size_t i = 0; i < n; ++i) u[i] = p.u[k.pos[i]], m[i] = p.m[k.pos[i]], sum_m += m[i];
  auto plateau_at = [&](double bs) {
    double sq = 0;
    for (double x : u) sq += bs > 0 ? slip::PlateauFraction(x / bs) : 1.0;
    return sum_m / sq;
  };
  const double M = plateau_at(k.beta_s);
  std::vector<double> e(n);
  double mean_q = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double q = k.beta_s > 0 ? slip::PlateauFraction(u[i] / k.beta_s) : 1.0;
    e[i] = m[i] - M * q, mean_q += q / static_cast<double>(n);
  }
  const Noise nz = slip::SerialNoise(e, 1);
  r.lag1_autocorrelation = nz.rho, r.effective_points = nz.n_eff;
  TorqueParts parts;
  parts.noise = {nz.se_mean / mean_q, nz.dof};
  if (p.offset_resid.size() >= 3) {
    // The same instrument noise at rest: the window's (better determined) correlation is a floor
    // for the offset's few points.
    const Noise off = slip::SerialNoise(p.offset_resid, 1, nz.rho);
    r.torque_offset.sd = off.se_mean, r.torque_offset.dof = off.dof;
  }
  parts.offset = {r.torque_offset.sd, r.torque_offset.dof};
  if (k.beta_s > 0)
    parts.correction = {0.5 * std::abs(plateau_at(k.beta_s * slip::kTwistScaleFactor) - plateau_at(k.beta_s / slip::kTwistScaleFactor)),
                        1e300};
  SlipWindow w;
  w.first = p.idx[k.pos.front()], w.last = p.idx[k.pos.back()], w.points = n;
  w.start_rad = t.beta_rad[w.first], w.end_rad = t.beta_rad[w.last];
  if (t.time_s.size() == t.beta_rad.size()) w.start_s = t.time_s[w.first], w.end_s = t.time_s[w.last];
  w.automatic = !o.window_lo;
  r.twist_scale_rad = k.beta_s;
  if (k.beta_s > 0) {
    w.x_start = u.front() / k.beta_s, w.x_end = u.back() / k.beta_s;
    w.deficit_start = 1 - slip::PlateauFraction(w.x_start);
  }
  w.correction = M / (sum_m / static_cast<double>(n)) - 1;
  const slip::Line line = slip::FitLine(u, m);
  w.slope_Nm_per_rad = line.slope;
  w.slope_upper = line.slope + fit::StudentTQuantile(0.5 * (1 + o.level), line.noise.dof) * line.se;
  const double S0 = k.beta_s > 0 ? 256 * M / (9 * std::numbers::pi * k.beta_s) : 0;
  w.stick_ratio_upper = w.slope_upper > 0 ? (S0 > 0 ? std::cbrt(w.slope_upper / S0) : 1.0) : 0.0;
  std::string why;
  if (!(k.beta_s > 0)) why = "the twist scale could not be found from the loading curve";
  else if (w.x_end - w.x_start < slip::kMinWindowX)
    why = "the window spans " + FormatSignificant(w.x_end - w.x_start, 4) + " twist scales (at least " + FormatSignificant(slip::kMinWindowX, 4) + " needed)";
  else if (w.stick_ratio_upper > slip::kMaxStickRatio)
    why = "the torque still rises over the window (slope " + FormatSignificant(line.slope, 4) + " N.m/rad, upper bound " +
          FormatSignificant(w.slope_upper, 4) + "; stick ratio up to " + FormatSignificant(w.stick_ratio_upper, 4) + " > " + FormatSignificant(slip::kMaxStickRatio, 4) + ")";
  if (!why.empty()) {
    r.status = "no_full_slip";
    r.warnings.push_back((o.window_lo ? "the window given is not in full slip: " : "no full slip: ") + why);
  }
  if (w.slope_upper < 0 && line.slope * (u.back() - u.front()) < -0.02 * M)
    r.warnings.push_back("the torque falls by " + FormatSignificant(-100 * line.slope * (u.back() - u.front()) / M, 4) +
                         " % over the window (wear, or a falling normal force?)");
  r.window = w;
  r.torque_slip = SlipValue{M};
  return parts;
}

// Mean normal force over the positions; its standard uncertainty (0 when from --P).
Part MeasureP(const TorsionTest& t, const Prepared& p, const std::vector<std::size_t>& pos, const SlipOptions& o,
              SlipRepeat& r) {
  double mean = 0, lo = INFINITY, hi = -INFINITY;
  for (std::size_t j : pos) mean += p.P[j], lo = std::min(lo, p.P[j]), hi = std::max(hi, p.P[j]);
  mean /= static_cast<double>(pos.size());
  if (mean == 0) throw InputError({Where(t), 0, 0}, "the normal force is zero over the window: expected a loaded contact");
  r.P_source = o.P_from_option ? "option" : "channel";
  Part part{0, 1e300};
  if (!o.P_from_option) {
    std::vector<double> e;
    for (std::size_t j : pos) e.push_back(p.P[j] - mean);
    const Noise nz = slip::SerialNoise(e, 1);
    part = {nz.se_mean, nz.dof};
    if (mean < 0)
      r.warnings.push_back("the normal force is negative (compression-sign convention): |P| = " + FormatSignificant(-mean, 4) + " N used");
    if ((hi - lo) > 0.1 * std::abs(mean))
      r.warnings.push_back("the normal force varies by " + FormatSignificant(100 * (hi - lo) / std::abs(mean), 4) +
                           " % over the window; the model assumes it constant (mean used)");
  }
  r.P = SlipValue{std::abs(mean), part.u, part.dof};
  return part;
}

// The contact radius: --a (with --a-sd) or Hertz at P; its relative standard uncertainty.
double ContactRadiusOf(const SlipOptions& o, double P, SlipRepeat& r) {
  if (o.hertz) {
    const SlipHertz& h = *o.hertz;
    const double R_rel = h.plate ? h.R : h.R / 2;
    r.a_source = "hertz";
    r.a.value = model::ContactRadius(P, R_rel, h.Estar);
    const double rel = std::hypot(h.R_sd / h.R, h.Estar_sd / h.Estar) / 3;
    if (rel == 0)
      r.warnings.push_back("a from Hertz with no uncertainty of R or E* (R_sd=, Estar_sd=): mu's interval leaves a's out");
    return rel;
  }
  r.a_source = "option";
  r.a.value = *o.a;
  const double sd = o.a_sd.value_or(0);
  if (sd == 0) r.warnings.push_back("a given without --a-sd: mu's interval leaves the uncertainty of a out");
  return sd / *o.a;
}

// mu = 16 M/(3 pi P a) with the interval from the relative parts (slip.h, UNCERTAINTY).
SlipValue MuOf(double M, const std::vector<Part>& rel_parts, const SlipRepeat& r, double level) {
  const double mu = model::MuFromSlipTorque(M, r.P.value, r.a.value);
  return WithInterval(mu, mu * Quadrature(rel_parts), CombinedDof(rel_parts), level);
}

void Budget(const std::vector<Part>& rel, SlipBudget& b) {
  const char* names[] = {"torque", "torque_offset", "plateau_correction", "P", "a"};
  double* shares[] = {&b.torque, &b.torque_offset, &b.plateau_correction, &b.P, &b.a};
  double total = 0;
  for (const auto& p : rel) total += p.u * p.u;
  double best = -1;
  for (std::size_t i = 0; i < rel.size(); ++i) {
    *shares[i] = total > 0 ? rel[i].u * rel[i].u / total : 0;
    if (total > 0 && *shares[i] > best) best = *shares[i], b.dominant = names[i];
  }
}

// no_full_slip: the plateau the loading curve heads for, from FitTorsion (exact curve, a held).
void Extrapolate(const TorsionTest& t, const Prepared& p, double P, SlipRepeat& r, double level) {
  TorsionTest lt;
  lt.source = t.source;
  for (std::size_t j = 0; j < p.u.size(); ++j) {
    if (!p.contact[j]) continue;
    const std::size_t i = p.idx[j];
    lt.beta_rad.push_back(p.u[j]);
    lt.torque_Nm.push_back(p.m[j]);
    lt.P_N.push_back(std::abs(p.P[j]));
    lt.omega_rad_s.push_back(t.omega_rad_s.size() == t.beta_rad.size() && std::isfinite(t.omega_rad_s[i]) ? r.sign * t.omega_rad_s[i] : 0.0);
    if (t.time_s.size() == t.beta_rad.size()) lt.time_s.push_back(t.time_s[i]);
  }
  TorsionFitOptions fo;
  fo.evaluator = model::Evaluator::kFast;  // the exact curve to <= 4 ulp (master_curve.h), 20x faster
  fo.a.fixed = r.a.value;
  fo.engine.confidence_level = level;
  try {
    const TorsionFitResult f = FitTorsion({lt}, fo);
    const DerivedQuantity& T = f.torque_max;
    if (!(T.value > 0) || !std::isfinite(T.value)) return;
    SlipRepeat::Extrapolated x;
    x.fit_status = ToString(f.status);
    const double sdT = T.standard_error.value_or(0);
    x.torque_max = WithInterval(T.value, sdT, 1e300, level);
    const double mu = model::MuFromSlipTorque(T.value, P, r.a.value);
    const double rel = std::hypot(sdT / T.value, r.P.sd / r.P.value * (r.a_source == "hertz" ? 4.0 / 3 : 1.0));
    x.mu = WithInterval(mu, mu * std::hypot(rel, r.a.sd / r.a.value), 1e300, level);
    x.note = "extrapolated: the plateau the loading curve heads for, from a fit of the loading curve with the exact model "
             "(fit status " + std::string(ToString(f.status)) + "); not a measured sliding torque";
    r.extrapolated = x;
  } catch (const std::exception& e) {
    r.warnings.push_back(std::string("no extrapolated estimate: ") + e.what());
  }
}

SlipRepeat AnalyseTest(const TorsionTest& t, const SlipOptions& o) {
  SlipRepeat r;
  r.source = t.source;
  r.status = "ok";
  const Prepared p = Prepare(t, o, r);
  Pick k = o.window_lo ? GivenWindow(t, p, *o.window_lo, *o.window_hi) : AutoWindow(p);
  if (!k.why_not.empty()) {
    r.status = "no_full_slip";
    r.warnings.push_back("no full slip: " + k.why_not);
    r.twist_scale_rad = k.beta_s;
    std::vector<std::size_t> all;
    for (std::size_t j = 0; j < p.u.size(); ++j)
      if (p.contact[j]) all.push_back(j);
    if (all.empty()) throw InputError({Where(t), 0, 0}, "no point of the loading branch is in contact (normal force ~ 0)");
    MeasureP(t, p, all, o, r);
    const double rel_a = ContactRadiusOf(o, r.P.value, r);
    r.a.sd = rel_a * r.a.value;
    Extrapolate(t, p, r.P.value, r, o.level);
    return r;
  }
  const TorqueParts tp = MeasureWindow(t, p, k, o, r);
  const Part P = MeasureP(t, p, k.pos, o, r);
  const double rel_a = ContactRadiusOf(o, r.P.value, r);
  const double kP = r.a_source == "hertz" ? 4.0 / 3 : 1.0;  // a ~ P^(1/3) under Hertz
  r.a = WithInterval(r.a.value, rel_a * r.a.value, 1e300, o.level);
  r.P = WithInterval(r.P.value, P.u, P.dof, o.level);
  const double M = r.torque_slip.value;
  r.torque_slip = WithInterval(M, Quadrature({tp.noise, tp.offset, tp.correction}),
                               CombinedDof({tp.noise, tp.offset, tp.correction}), o.level);
  r.torque_offset = WithInterval(r.torque_offset.value, r.torque_offset.sd, r.torque_offset.dof, o.level);
  const std::vector<Part> rel = {{tp.noise.u / M, tp.noise.dof}, {tp.offset.u / M, tp.offset.dof},
                                 {tp.correction.u / M, 1e300}, {kP * P.u / r.P.value, P.dof}, {rel_a, 1e300}};
  r.mu = MuOf(M, rel, r, o.level);
  Budget(rel, r.budget);
  if (k.peak) {
    double sum = 0;
    std::size_t cnt = 0;
    const std::size_t lo = *k.peak >= p.h ? *k.peak - p.h : 0, hi = std::min(p.u.size() - 1, *k.peak + p.h);
    for (std::size_t j = lo; j <= hi; ++j)
      if (p.contact[j]) sum += p.m[j], ++cnt;
    const double Mp = sum / static_cast<double>(cnt);
    const Part noise{tp.noise.u * std::sqrt(static_cast<double>(k.pos.size()) / static_cast<double>(cnt)), tp.noise.dof};
    r.torque_peak = WithInterval(Mp, Quadrature({noise, tp.offset}), CombinedDof({noise, tp.offset}), o.level);
    std::vector<Part> rs = rel;
    rs[0] = {noise.u / Mp, noise.dof}, rs[1] = {tp.offset.u / Mp, tp.offset.dof}, rs[2] = {0, 1e300};
    r.mu_static = MuOf(Mp, rs, r, o.level);
  }
  if (r.status != "ok") Extrapolate(t, p, r.P.value, r, o.level);
  return r;
}

void CheckOptions(const SlipOptions& o) {
  if (o.a && o.hertz) throw UsageError("give the contact radius either by --a or by --hertz, not both");
  if (!o.a && !o.hertz) throw UsageError("the contact radius is needed: --a 5mm [--a-sd 0.2mm] or --hertz R=35mm,Estar=5MPa[,plate]");
  if (o.a && !(*o.a > 0 && std::isfinite(*o.a))) throw UsageError("--a: must be positive");
  if (o.a_sd && !(*o.a_sd >= 0 && std::isfinite(*o.a_sd))) throw UsageError("--a-sd: must be >= 0");
  if (o.hertz && !(o.hertz->R > 0 && o.hertz->Estar > 0 && o.hertz->R_sd >= 0 && o.hertz->Estar_sd >= 0))
    throw UsageError("--hertz: R and Estar must be positive, R_sd and Estar_sd >= 0");
  if (!(o.level > 0 && o.level < 1)) throw UsageError("--level: must be in (0, 1)");
  if (o.window_lo.has_value() != o.window_hi.has_value() || (o.window_lo && !(*o.window_lo < *o.window_hi)))
    throw UsageError("--window: expected LO:HI with LO < HI");
}

// The mean of the ok repeats' mu (slip.h, REPEATS).
void MeanOfRepeats(SlipResult& res, const SlipOptions& o) {
  std::vector<double> mus, statics;
  for (const auto& r : res.repeats)
    if (r.status == "ok") {
      mus.push_back(r.mu.value);
      if (r.mu_static) statics.push_back(r.mu_static->value);
    }
  if (mus.size() < 2) {
    if (res.repeats.size() >= 2) res.warnings.push_back("fewer than two repeats reached full slip: no mean");
    return;
  }
  // a common to all repeats (--a with --a-sd, or Hertz's R and E*) does not average out.
  const double rel_a = o.hertz ? std::hypot(o.hertz->R_sd / o.hertz->R, o.hertz->Estar_sd / o.hertz->Estar) / 3
                               : o.a_sd.value_or(0) / *o.a;
  auto mean_of = [&](const std::vector<double>& v, double* sd, double* share_between) {
    const double k = static_cast<double>(v.size());
    double mean = 0, ss = 0;
    for (double x : v) mean += x / k;
    for (double x : v) ss += (x - mean) * (x - mean);
    *sd = std::sqrt(ss / (k - 1));
    const std::vector<Part> parts = {{*sd / std::sqrt(k), k - 1}, {rel_a * mean, 1e300}};
    const double total = Quadrature(parts);
    if (share_between) *share_between = total > 0 ? parts[0].u * parts[0].u / (total * total) : 1;
    return WithInterval(mean, total, CombinedDof(parts), o.level);
  };
  SlipResult::Mean m;
  m.n = mus.size();
  m.mu = mean_of(mus, &m.sd, &m.share_between);
  m.share_a = 1 - m.share_between;
  if (statics.size() >= 2) {
    double sd = 0;
    m.mu_static = mean_of(statics, &sd, nullptr);
  }
  res.mean = m;
}

}  // namespace

SlipResult SlipAnalysis(const std::vector<TorsionTest>& tests, const SlipOptions& options) {
  CheckOptions(options);
  if (tests.empty()) throw UsageError("slip: no test to analyse");
  SlipResult res;
  res.level = options.level;
  res.status = "ok";
  for (const auto& t : tests) {
    res.repeats.push_back(AnalyseTest(t, options));
    const SlipRepeat& r = res.repeats.back();
    if (r.status != "ok" && res.status == "ok") res.status = r.status;
    for (const auto& w : r.warnings) res.warnings.push_back(tests.size() > 1 ? Where(t) + ": " + w : w);
  }
  MeanOfRepeats(res, options);
  return res;
}

}  // namespace twistfit::analysis
