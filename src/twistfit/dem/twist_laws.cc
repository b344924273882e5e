#include "twistfit/dem/twist_laws.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "twistfit/model/hertz.h"
#include "twistfit/model/torsion.h"

namespace twistfit::dem {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kPressurePoints = 129;
constexpr double kSlipClaim = 0.01;

std::vector<double> PressureGrid(const Scene& s) {
  if (s.P_min == s.P_max) return {s.P_min};
  std::vector<double> P(kPressurePoints);
  const double l0 = std::log(s.P_min), l1 = std::log(s.P_max);
  for (int i = 0; i < kPressurePoints; ++i)
    P[i] = i == 0 ? s.P_min : i == kPressurePoints - 1 ? s.P_max
                            : std::exp(l0 + (l1 - l0) * i / (kPressurePoints - 1));
  return P;
}

struct Extremes {
  double max_r = -1e300, min_r = 1e300;  // signed relative errors
  double worst_abs = -1, worst_P = 0, worst_twist = 0;
  void Add(double r, double P, double beta) {
    max_r = std::max(max_r, r);
    min_r = std::min(min_r, r);
    if (std::abs(r) > worst_abs) worst_abs = std::abs(r), worst_P = P, worst_twist = beta;
  }
};

// The extremes of M_law/M_exact - 1 over the scene (see the header for why three twists per P).
Extremes Scan(const Candidate& law, const Contact& c, const Scene& s, const std::vector<double>& grid) {
  Extremes e;
  for (const double P : grid) {
    const double k = law.Stiffness(c, P), limit = law.Limit(c, P);
    e.Add(k / c.InitialStiffness(P) - 1, P, 0);
    const double kink = limit / k;
    if (kink < s.twist_max) e.Add(limit / c.ExactTorque(P, kink) - 1, P, kink);
    e.Add(std::min(k * s.twist_max, limit) / c.ExactTorque(P, s.twist_max) - 1, P, s.twist_max);
  }
  return e;
}

void Finish(Candidate& law, const Contact& c, const Scene& s, const std::vector<double>& grid) {
  if (law.kind == LawKind::kNone) {
    law.max_rel_error = 1, law.worst_P = s.P_min, law.worst_twist = s.twist_max;
    law.slip_rel_error = 1;
  } else {
    const Extremes e = Scan(law, c, s, grid);
    law.max_rel_error = e.worst_abs, law.worst_P = e.worst_P, law.worst_twist = e.worst_twist;
    double ratio_lo = 1e300, ratio_hi = 0, slip = 0;
    for (const double P : grid) {
      const double ratio = law.Stiffness(c, P) / c.InitialStiffness(P);
      ratio_lo = std::min(ratio_lo, ratio), ratio_hi = std::max(ratio_hi, ratio);
      slip = std::max(slip, std::abs(law.Limit(c, P) / c.SlipTorque(P) - 1));
    }
    law.stiffness_ratio_min = ratio_lo, law.stiffness_ratio_max = ratio_hi, law.slip_rel_error = slip;
  }
  law.within_tolerance = law.max_rel_error <= s.tolerance;
  law.claims_slip_torque = law.slip_rel_error <= kSlipClaim;
}

// sds: mu_twist exact at the harmonic mean of a, k by bisection on log k until the largest
// positive and the largest negative error balance (both move monotonically with k).
Candidate MakeSds(const Contact& c, const Scene& s, const std::vector<double>& grid) {
  Candidate law;
  law.kind = LawKind::kSds;
  const double a_lo = c.ContactRadius(s.P_min), a_hi = c.ContactRadius(s.P_max);
  const double a_rep = 2 / (1 / a_lo + 1 / a_hi);
  law.P_rep = 4 * c.Estar * a_rep * a_rep * a_rep / (3 * c.R_rel);
  law.mu_twist = 3 * kPi / 16 * c.mu * a_rep;
  double lo = std::log(c.InitialStiffness(s.P_min)) - std::log(64.0);
  double hi = std::log(c.InitialStiffness(s.P_max)) + std::log(64.0);
  auto balance = [&](double log_k) {
    law.k_twist = std::exp(log_k);
    const Extremes e = Scan(law, c, s, grid);
    return e.max_r + e.min_r;
  };
  for (int it = 0; it < 100 && hi - lo > 1e-13; ++it) {
    const double mid = 0.5 * (lo + hi);
    (balance(mid) > 0 ? hi : lo) = mid;
  }
  law.k_twist = std::exp(0.5 * (lo + hi));
  law.gamma_twist = law.k_twist * c.eta / c.G;
  law.P_stiffness = law.k_twist * c.Estar / (4 * c.G * c.R_rel);
  return law;
}

}  // namespace

double Contact::ContactRadius(double P) const { return model::ContactRadius(P, R_rel, Estar); }
double Contact::InitialStiffness(double P) const { return model::InitialStiffness(G, ContactRadius(P)); }
double Contact::SlipTorque(double P) const { return model::FullSlipTorque(mu, P, ContactRadius(P)); }
double Contact::ExactTorque(double P, double beta) const {
  model::Params p;
  p.mu = mu, p.G = G, p.eta = 0, p.a = ContactRadius(P);
  return model::TwistMoment(p, P, beta, 0, model::Evaluator::kExact).elastic;
}

Contact FruitPairContact(const Material& m, double R) {
  Contact c;
  c.G = m.G.value / 2;
  c.eta = m.has_eta ? m.eta.value / 2 : 0;
  c.mu = m.mu.value;
  c.nu = m.nu;
  c.R_rel = R / 2;
  c.Estar = m.E.value / (2 * (1 - m.nu * m.nu));
  return c;
}

const char* LawName(LawKind k) {
  switch (k) {
    case LawKind::kNone: return "none";
    case LawKind::kSds: return "sds";
    case LawKind::kMarshall: return "marshall";
  }
  return "?";
}

double Candidate::Stiffness(const Contact& c, double P) const {
  switch (kind) {
    case LawKind::kNone: return 0;
    case LawKind::kSds: return k_twist;
    case LawKind::kMarshall: {
      // LAMMPS: k_t = 8 G* a (mindlin, NULL), k_twist = 0.5 k_t a^2; G* from E, nu of both
      // bodies: 1/G* = 2 (2 - nu)(1 + nu)/E + same = 4 (2 - nu)(1 + nu)/E.
      const double E = 2 * c.Estar * (1 - c.nu * c.nu);
      const double Gstar = E / (4 * (2 - c.nu) * (1 + c.nu));
      const double a = c.ContactRadius(P);
      return 0.5 * (8 * Gstar * a) * a * a;
    }
  }
  return 0;
}

double Candidate::Limit(const Contact& c, double P) const {
  switch (kind) {
    case LawKind::kNone: return 0;
    case LawKind::kSds: return mu_twist * P;
    case LawKind::kMarshall: return 2.0 / 3.0 * c.ContactRadius(P) * c.mu * P;
  }
  return 0;
}

double Candidate::Torque(const Contact& c, double P, double beta) const {
  const double m = std::min(Stiffness(c, P) * std::abs(beta), Limit(c, P));
  return beta < 0 ? -m : m;
}

std::vector<Candidate> EvaluateLaws(const Contact& c, const Scene& s) {
  const std::vector<double> grid = PressureGrid(s);
  std::vector<Candidate> out(3);
  out[0].kind = LawKind::kNone;
  out[1] = MakeSds(c, s, grid);
  out[2].kind = LawKind::kMarshall;
  for (auto& law : out) Finish(law, c, s, grid);
  return out;
}

}  // namespace twistfit::dem
