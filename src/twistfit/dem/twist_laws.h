// twistfit/dem/twist_laws.h — DEM twisting laws against the exact model, over a scene's range.
//
// The contact: two fruits of the material (what a DEM code's particle-particle law describes),
// each of radius R (so the relative radius is R/2), pair moduli G = G_material/2 and
// eta = eta_material/2, Hertz E* = E/(2(1 - nu^2)) and contact radius
//   a(P) = (3 P (R/2) / (4 E*))^(1/3)                        (model/hertz.h)
// The exact (elastic, omega -> 0) twisting moment is model::TwistMoment with these values:
//   initial stiffness S0 = 16/3 G a^3, slip torque M_max = 3 pi/16 mu P a.
//
// Candidate laws, all of the form M = min(k beta, limit) on loading (a spring and a Coulomb
// slider, LAMMPS pair granular; the damping term gamma omega is left out: errors are quasi-static):
//   none      M = 0 (a code with no twisting law)                       error 1 by definition
//   sds       k, gamma, mu_twist constants; limit = mu_twist P. mu_twist [m] is set at the
//             representative P_rep where a(P_rep) is the harmonic mean of a at the range's ends
//             (minimax slip error over the range), mu_twist = 3 pi/16 mu a(P_rep); k is chosen
//             for the whole range (minimax of the relative torque error, bisection);
//             gamma = k eta/G (the exact viscous/elastic ratio at full stick, M_v = eta omega/G S_e).
//   marshall  LAMMPS `twisting marshall` with `tangential mindlin NULL` on hertz/material:
//             k_t = 8 G* a with G* = E/(4 (2 - nu)(1 + nu)) = G_material/(2 (2 - nu)), then
//             k = 0.5 k_t a^2 = 4 G* a^3 and limit = (2/3) a mu P. Hence
//             k/S0 = 3/(4 (2 - nu)) (0.441 at nu = 0.3: 55.9 % below) and
//             limit/M_max = 32/(9 pi) = 1.1318 (13.2 % high), at every P.
// Order of simplicity (the export takes the first one within tolerance): none, sds (constants,
// independent of the contact state), marshall (follows the contact radius).
//
// Error of a law: the largest |M_law/M_exact - 1| over P in [P_min, P_max] and beta in
// (0, twist_max] (at beta -> 0 the stiffness ratio k/S0 - 1). Because M_exact is concave in beta
// with M_exact(0) = 0, the ratio rises up to the law's kink beta_k = limit/k and falls after it,
// so for each P the extremes are at beta -> 0, at beta_k (when inside) and at twist_max; P is
// scanned on 129 log-spaced points including both ends. Exact evaluator throughout.
#pragma once

#include <string>
#include <vector>

#include "twistfit/dem/material.h"

namespace twistfit::dem {

struct Scene {
  double P_min = 0, P_max = 0;  // normal force range [N], 0 < P_min <= P_max
  double twist_max = 0;         // largest twist [rad], > 0
  double R = 0;                 // fruit (particle) radius [m]
  double tolerance = 0.05;      // largest acceptable relative torque error, (0, 1)
};

// The fruit-fruit contact of the material (see the header comment).
struct Contact {
  double G = 0, eta = 0, mu = 0, nu = 0;  // pair values
  double R_rel = 0;                       // relative radius R/2 [m]
  double Estar = 0;                       // E/(2 (1 - nu^2)) [Pa]
  double ContactRadius(double P) const;   // Hertz a(P) [m]
  double InitialStiffness(double P) const;  // 16/3 G a^3 [N.m/rad]
  double SlipTorque(double P) const;        // 3 pi/16 mu P a [N.m]
  double ExactTorque(double P, double beta) const;  // model::TwistMoment, exact, omega = 0
};
Contact FruitPairContact(const Material& m, double R);

enum class LawKind { kNone, kSds, kMarshall };
const char* LawName(LawKind k);

struct Candidate {
  LawKind kind = LawKind::kNone;
  // sds constants (0 for the others): k_twist [N.m/rad], gamma_twist [N.m.s/rad], mu_twist [m].
  double k_twist = 0, gamma_twist = 0, mu_twist = 0;
  double P_rep = 0;      // sds: where mu_twist is exact [N]; P_stiffness: where k = S0 [N]
  double P_stiffness = 0;
  double max_rel_error = 1;           // over the scene
  double worst_P = 0, worst_twist = 0;  // where it is reached (twist 0 = the stiffness limit)
  double stiffness_ratio_min = 0, stiffness_ratio_max = 0;  // k/S0 over the P range
  double slip_rel_error = 1;  // max |limit/M_max - 1| over the P range
  bool within_tolerance = false;
  bool claims_slip_torque = false;  // slip_rel_error <= 1 %
  // The law at one normal force (loading branch, omega = 0).
  double Stiffness(const Contact& c, double P) const;
  double Limit(const Contact& c, double P) const;
  double Torque(const Contact& c, double P, double beta) const;
};

// Every candidate, in order of simplicity, with its error over the scene.
std::vector<Candidate> EvaluateLaws(const Contact& c, const Scene& s);

}  // namespace twistfit::dem
