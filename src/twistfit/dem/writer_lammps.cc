// LAMMPS (29 Sep 2021, GRANULAR package): an input fragment for `include`.
// Checked against the source of pair_granular.cpp of that version and by running lmp
// (tests/dem/test_dem_lammps.cc):
//   hertz/material E damp nu: F_n = 4/3 E* sqrt(R_eff) delta^(3/2), E* = E/(2 (1 - nu^2)) for one
//     material, a = sqrt(R_eff delta) (Hertz);
//   tangential mindlin NULL xgamma_t mu: k_t = 8 G* a, G* = E/(4 (2 - nu)(1 + nu));
//   twisting sds k gamma mu_t: M = -k theta - gamma omega_n, |M| <= mu_t F_n;
//   twisting marshall: k = 0.5 k_t a^2, gamma = 0.5 gamma_t a^2, mu_t = 2/3 a mu.
#include <cstdio>

#include "twistfit/common/format.h"
#include "twistfit/dem/export.h"
#include "twistfit/dem/writer_common.h"

namespace twistfit::dem {

std::string WriteLammps(const Export& e) {
  const Material& m = e.material;
  const Candidate& law = e.law();
  std::string out = detail::Header(e, "# ", "LAMMPS pair granular (include this file)");
  out += "# Units: SI. The including input must use `units si` (a fragment cannot set it: `units`\n";
  out += "#   comes before the box), `atom_style sphere` and `comm_modify vel yes`.\n";
  out += "# Define before `include` what the fit cannot give (no number is guessed here):\n";
  out += "#   variable twistfit_restitution equal ...        normal coefficient of restitution (damping tsuji)\n";
  out += "#   variable twistfit_tangential_damping equal ... tangential damping / normal damping (xgamma_t)\n";
  if (law.kind == LawKind::kMarshall && m.has_eta)
    out += "# marshall: the twisting damping is 0.5 xgamma_t gamma_n a^2 (gamma_n the normal damping); the\n"
           "#   fit's viscous moment at full stick is (16/3) eta a^3 omega with eta = " +
           FormatDouble(e.contact.eta) + " Pa.s (pair).\n";
  out += ErrorReport(e, "# ");
  out += "pair_style granular\n";
  out += "pair_coeff * * hertz/material " + FormatDouble(m.E.value) + " ${twistfit_restitution} " + FormatDouble(m.nu) +
         " damping tsuji tangential mindlin NULL ${twistfit_tangential_damping} " + FormatDouble(m.mu.value);
  switch (law.kind) {
    case LawKind::kNone: out += " twisting none\n"; break;
    case LawKind::kSds:
      out += " twisting sds " + FormatDouble(law.k_twist) + " " + FormatDouble(law.gamma_twist) + " " +
             FormatDouble(law.mu_twist) + "\n";
      break;
    case LawKind::kMarshall: out += " twisting marshall\n"; break;
  }
  return out;
}

}  // namespace twistfit::dem
