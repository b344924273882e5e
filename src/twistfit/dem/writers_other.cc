// The shared header and the LIGGGHTS, Yade and EDEM writers. Each says what its code has for
// twisting and carries the same error report as the LAMMPS fragment.
#include <cstdio>

#include "twistfit/common/format.h"
#include "twistfit/dem/export.h"
#include "twistfit/dem/writer_common.h"

namespace twistfit::dem {
namespace detail {

std::string Describe(const Estimate& v, const char* unit, double level) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.6g%s%s", v.value, *unit ? " " : "", unit);
  std::string s = buf;
  if (v.lo && v.hi) {
    std::snprintf(buf, sizeof buf, " (%g %% interval %.6g .. %.6g", 100 * level, *v.lo, *v.hi);
    s += buf;
    s += v.sd ? "" : ")";
  }
  if (v.sd) {
    std::snprintf(buf, sizeof buf, "%s%s %.4g)", v.lo && v.hi ? ", " : " (",
                  v.sd_kind == "tau" ? "between-fruit sd (DerSimonian-Laird tau)" : "sd of the samples, measurement error included",
                  *v.sd);
    s += buf;
  }
  return s;
}

std::string Header(const Export& e, const std::string& c, const std::string& title) {
  const Material& m = e.material;
  const double lv = e.fit.level;
  std::string out = c + "twistfit " + e.version + " dem --code " + e.code + ": " + title + "\n";
  out += c + "Source: " + e.fit.source + " (" + e.fit.kind + ", status " + e.fit.status +
         (e.fit.kind == "batch_group" ? ", " + std::to_string(e.fit.samples) + " fruits" : "") + ")\n";
  if (!e.fit.reason.empty()) out += c + "  NOT OK: " + e.fit.reason + " (used with --force)\n";
  out += c + "Mapping: --pair " + PairKindName(e.pair) +
         (e.pair == PairKind::kIdentical ? ": G_material = 2 G_fit, eta_material = 2 eta_fit"
                                         : ": G_material = G_fit, eta_material = eta_fit") +
         "; E = 2 G_material (1 + nu)\n";
  out += c + "  E   = " + Describe(m.E, "Pa", lv) + "\n";
  out += c + "  nu  = " + FormatDouble(m.nu) + " (given)\n";
  out += c + "  G   = " + Describe(m.G, "Pa", lv) + "\n";
  out += c + "  mu  = " + Describe(m.mu, "", lv) + "\n";
  if (m.has_eta) out += c + "  eta = " + Describe(m.eta, "Pa.s", lv) + "\n";
  else out += c + "  eta: not determined by the fit (elastic model)\n";
  return out;
}

}  // namespace detail

std::string WriteLiggghts(const Export& e) {
  const Material& m = e.material;
  std::string out = detail::Header(e, "# ", "LIGGGHTS pair gran (one atom type)");
  out += "# LIGGGHTS has no twisting law of its own: `rolling_friction cdt|epsd|epsd2|epsd3 torsionTorque on`\n";
  out += "#   only lets the twist drive the rolling law (rolling coefficient and stiffness), so the\n";
  out += "#   twisting torque below is not represented (law none).\n";
  out += "# Define before this what the fit cannot give: variable twistfit_restitution equal ...\n";
  out += ErrorReport(e, "# ");
  out += "fix twistfit_E all property/global youngsModulus peratomtype " + FormatDouble(m.E.value) + "\n";
  out += "fix twistfit_nu all property/global poissonsRatio peratomtype " + FormatDouble(m.nu) + "\n";
  out += "fix twistfit_e all property/global coefficientRestitution peratomtypepair 1 ${twistfit_restitution}\n";
  out += "fix twistfit_mu all property/global coefficientFriction peratomtypepair 1 " + FormatDouble(m.mu.value) + "\n";
  out += "pair_style gran model hertz tangential history\n";
  out += "pair_coeff * *\n";
  return out;
}

std::string WriteYade(const Export& e) {
  const Material& m = e.material;
  const Candidate& law = e.law();
  std::string out = detail::Header(e, "# ", "Yade (Python)");
  out += "# Yade's Hertz-Mindlin law (FrictMat, Ip2_FrictMat_FrictMat_MindlinPhys,\n";
  out += "#   Law2_ScGeom_MindlinPhys_Mindlin) has no twisting torque. A twist spring with a slider\n";
  out += "#   (the sds law) exists in the linear cohesive-frictional law (CohFrictMat with\n";
  out += "#   momentRotationLaw=True, Law2_ScGeom6D_CohFrictPhys_CohesionMoment), whose normal law\n";
  out += "#   is linear, not Hertz; its twist stiffness is alphaKtw * ks * R1 * R2 (ks its shear\n";
  out += "#   stiffness) and its twist limit set by etaTwist: set them to reach the values below.\n";
  out += ErrorReport(e, "# ");
  out += "from math import atan\n";
  out += "twistfit_material = FrictMat(young=" + FormatDouble(m.E.value) + ", poisson=" + FormatDouble(m.nu) +
         ", frictionAngle=atan(" + FormatDouble(m.mu.value) + "))  # add density=...\n";
  if (law.kind == LawKind::kSds) {
    out += "twistfit_twist = {'k_twist': " + FormatDouble(law.k_twist) + ",  # N.m/rad\n";
    out += "                  'gamma_twist': " + FormatDouble(law.gamma_twist) + ",  # N.m.s/rad\n";
    out += "                  'twist_limit_per_normal_force': " + FormatDouble(law.mu_twist) + "}  # m\n";
  } else {
    out += "twistfit_twist = None  # no twisting law\n";
  }
  return out;
}

std::string WriteEdem(const Export& e) {
  const Material& m = e.material;
  std::string out = detail::Header(e, "# ", "EDEM parameter table");
  out += "# EDEM's built-in Hertz-Mindlin (no slip) model has no twisting torque (law none); a\n";
  out += "#   twisting law needs a custom contact model (EDEM API): the sds values are given for one.\n";
  out += "# Not from the fit: coefficient of restitution (set it in EDEM's interaction table).\n";
  out += ErrorReport(e, "# ");
  out += "parameter,value,unit,interval_lo,interval_hi,between_fruit_sd\n";
  auto row = [&](const char* name, const Estimate& v, const char* unit) {
    out += std::string(name) + "," + FormatDouble(v.value) + "," + unit + "," + (v.lo ? FormatDouble(*v.lo) : "") + "," +
           (v.hi ? FormatDouble(*v.hi) : "") + "," + (v.sd ? FormatDouble(*v.sd) : "") + "\n";
  };
  Estimate nu;
  nu.value = m.nu;
  row("shear_modulus", m.G, "Pa");
  row("youngs_modulus", m.E, "Pa");
  row("poissons_ratio", nu, "");
  row("coefficient_of_static_friction", m.mu, "");
  if (m.has_eta) row("viscosity", m.eta, "Pa.s");
  const Candidate* found = nullptr;
  for (const Candidate& k : e.candidates)
    if (k.kind == LawKind::kSds) found = &k;
  const Candidate& sds = *found;  // EvaluateLaws always has one
  out += "custom_sds_k_twist," + FormatDouble(sds.k_twist) + ",N.m/rad,,,\n";
  out += "custom_sds_gamma_twist," + FormatDouble(sds.gamma_twist) + ",N.m.s/rad,,,\n";
  out += "custom_sds_mu_twist," + FormatDouble(sds.mu_twist) + ",m,,,\n";
  return out;
}

}  // namespace twistfit::dem
