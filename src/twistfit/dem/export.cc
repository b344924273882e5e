#include "twistfit/dem/export.h"

#include <cmath>
#include <cstdio>

#include "twistfit/common/error.h"
#include "twistfit/common/format.h"

namespace twistfit::dem {
namespace {

std::string Percent(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100 * v);
  return buf;
}

void CheckScene(const Scene& s) {
  if (!(s.P_min > 0) || !(s.P_max >= s.P_min) || !std::isfinite(s.P_max))
    throw UsageError("--P-range: expected LO:HI with 0 < LO <= HI, found " + FormatDouble(s.P_min) + ":" + FormatDouble(s.P_max));
  if (!(s.twist_max > 0) || !std::isfinite(s.twist_max))
    throw UsageError("--twist-max: expected a positive twist (e.g. 0.05rad), found " + FormatDouble(s.twist_max));
  if (!(s.R > 0) || !std::isfinite(s.R))
    throw UsageError("--R: expected the fruit's radius (> 0, e.g. 35mm), found " + FormatDouble(s.R));
  if (!(s.tolerance > 0 && s.tolerance < 1))
    throw UsageError("--tolerance: expected a relative torque error in (0, 1), found " + FormatDouble(s.tolerance));
}

}  // namespace

const std::vector<CodeWriter>& Codes() {
  static const std::vector<CodeWriter> codes = {
      {"lammps", "LAMMPS pair granular: an include-able input fragment",
       {LawKind::kNone, LawKind::kSds, LawKind::kMarshall}, &WriteLammps},
      {"liggghts", "LIGGGHTS pair gran (hertz, tangential history): no twisting law", {LawKind::kNone}, &WriteLiggghts},
      {"yade", "Yade: Hertz-Mindlin material and the CohFrictMat twist spring-slider (Python)",
       {LawKind::kNone, LawKind::kSds}, &WriteYade},
      {"edem", "EDEM Hertz-Mindlin (no slip): a parameter table; no built-in twisting law", {LawKind::kNone}, &WriteEdem},
  };
  return codes;
}

const CodeWriter* FindCode(const std::string& name) {
  for (const auto& c : Codes())
    if (name == c.name) return &c;
  return nullptr;
}

std::string KnownCodes() {
  std::string s;
  for (const auto& c : Codes()) s += (s.empty() ? "" : ", ") + std::string(c.name);
  return s;
}

Export MakeExport(const PairFit& fit, PairKind pair, double nu, const Scene& scene, const std::string& code,
                  const std::string& version) {
  const CodeWriter* writer = FindCode(code);
  if (!writer) throw UsageError("--code: unknown code \"" + code + "\" (known: " + KnownCodes() + ")");
  CheckScene(scene);
  Export e;
  e.code = code;
  e.pair = pair;
  e.fit = fit;
  e.material = MapMaterial(fit, pair, nu);
  e.scene = scene;
  e.contact = FruitPairContact(e.material, scene.R);
  e.candidates = EvaluateLaws(e.contact, scene);
  e.version = version;
  bool found = false;
  std::size_t best = 0;
  for (std::size_t i = 0; i < e.candidates.size(); ++i) {
    bool has = false;
    for (const LawKind k : writer->laws) has = has || k == e.candidates[i].kind;
    e.available.push_back(has);
    if (!has) continue;
    if (!found && e.candidates[i].within_tolerance) e.chosen = i, found = true;
    if (e.candidates[i].max_rel_error < e.candidates[best].max_rel_error || !e.available[best]) best = i;
  }
  if (!found) e.chosen = best;
  e.status = found ? "ok" : "no_law_within_tolerance";
  e.notes.push_back("errors are quasi-static (omega -> 0): the damping terms are not in max_rel_error");
  if (!e.material.has_eta)
    e.notes.push_back("eta is not determined by the fit (elastic model): no viscous twisting damping (gamma_twist = 0)");
  if (pair == PairKind::kPlate)
    e.notes.push_back("the laws are for fruit-fruit contacts (pair G = G_material/2 = G_fit/2); a fruit-wall contact "
                      "(rigid wall) is not written");
  return e;
}

std::string ErrorReport(const Export& e, const std::string& c) {
  const Scene& s = e.scene;
  std::string out;
  out += c + "Twisting laws against the exact model (elastic, slow twist) for fruit-fruit contacts,\n";
  out += c + "R = " + FormatSignificant(s.R, 4) + " m, P in [" + FormatSignificant(s.P_min, 4) + ", " + FormatSignificant(s.P_max, 4) + "] N, twist in [0, " +
         FormatSignificant(s.twist_max, 4) + "] rad, tolerance " + Percent(s.tolerance) + ":\n";
  out += c + "  law       max rel. error  at P [N]  at twist [rad]  k/S0 over P      |slip/exact-1|  here\n";
  for (std::size_t i = 0; i < e.candidates.size(); ++i) {
    const Candidate& k = e.candidates[i];
    char line[200];
    std::snprintf(line, sizeof line, "  %-9s %14s  %8.4g  %14.4g  %6.3g .. %-6.3g  %11.1f%%  %s%s\n", LawName(k.kind),
                  Percent(k.max_rel_error).c_str(), k.worst_P, k.worst_twist, k.stiffness_ratio_min,
                  k.stiffness_ratio_max, 100 * k.slip_rel_error,
                  e.available[i] ? "yes" : "no", i == e.chosen ? "  <- exported" : "");
    out += c + line;
  }
  if (e.status == "ok") {
    out += c + "Exported: " + LawName(e.law().kind) + ", the simplest law here within the tolerance (max error " +
           Percent(e.law().max_rel_error) + ").\n";
  } else {
    out += c + "NO LAW of this code is within the tolerance " + Percent(s.tolerance) + ": exported the closest, " +
           LawName(e.law().kind) + ", off by up to " + Percent(e.law().max_rel_error) +
           " (status no_law_within_tolerance, exit 1).\n";
  }
  if (e.law().kind == LawKind::kNone)
    out += c + "With no twisting law the contact transmits no twisting torque at all (error 100 %).\n";
  for (const auto& note : e.notes) out += c + "Note: " + note + ".\n";
  return out;
}

}  // namespace twistfit::dem
