// The twistfit.dem/1 JSON (docs/cli.md "dem"). Numbers are shortest round-trip doubles
// (nlohmann prints doubles that way).
#include <nlohmann/json.hpp>

#include "twistfit/dem/export.h"

namespace twistfit::dem {
namespace {

using nlohmann::json;

json LawParameters(const Export& e, const Candidate& k) {
  json p = json::object();
  switch (k.kind) {
    case LawKind::kNone: break;
    case LawKind::kSds:
      p["k_twist_Nm_per_rad"] = k.k_twist;
      p["gamma_twist_Nms_per_rad"] = k.gamma_twist;
      p["mu_twist_m"] = k.mu_twist;
      p["P_rep_N"] = k.P_rep;
      p["P_stiffness_N"] = k.P_stiffness;
      break;
    case LawKind::kMarshall: {
      // What LAMMPS derives per contact, at the ends of the range.
      const Contact& c = e.contact;
      p["k_twist_Nm_per_rad"] = {k.Stiffness(c, e.scene.P_min), k.Stiffness(c, e.scene.P_max)};
      p["mu_twist_m"] = {2.0 / 3.0 * c.ContactRadius(e.scene.P_min) * c.mu, 2.0 / 3.0 * c.ContactRadius(e.scene.P_max) * c.mu};
      p["derived"] = "k_twist = 0.5 k_t a^2, k_t = 8 G* a, G* = E/(4 (2 - nu)(1 + nu)); mu_twist = 2/3 a mu";
      break;
    }
  }
  return p;
}

json Interval(const Estimate& v) {
  json j = json::object();
  if (v.lo && v.hi) j["lo"] = *v.lo, j["hi"] = *v.hi;
  if (v.sd) {
    j["sd"] = *v.sd;
    j["sd_kind"] = v.sd_kind == "tau" ? "tau: between-fruit sd, DerSimonian-Laird (each fit's measurement error removed)"
                                      : "sd: the samples' sd (includes each fit's measurement error; no tau in groups.csv)";
  }
  return j;
}

}  // namespace

std::string ToJson(const Export& e) {
  const Material& m = e.material;
  json j;
  j["schema"] = "twistfit.dem/1";
  j["twistfit_version"] = e.version;
  j["status"] = e.status;
  j["code"] = e.code;
  j["material"] = {{"G_Pa", m.G.value}, {"E_Pa", m.E.value}, {"nu", m.nu}, {"mu", m.mu.value}};
  if (m.has_eta) j["material"]["eta_Pa_s"] = m.eta.value;
  // The intervals (at the fit's level) and between-fruit spreads, mapped through the same formulas.
  json iv = {{"level", e.fit.level}, {"G_Pa", Interval(m.G)}, {"E_Pa", Interval(m.E)}, {"mu", Interval(m.mu)}};
  if (m.has_eta) iv["eta_Pa_s"] = Interval(m.eta);
  j["material_uncertainty"] = iv;
  j["pair"] = PairKindName(e.pair);
  j["contact_law"] = LawName(e.law().kind);
  j["parameters"] = LawParameters(e, e.law());
  j["max_rel_error"] = e.law().max_rel_error;
  j["within_tolerance"] = e.law().within_tolerance;
  j["tolerance"] = e.scene.tolerance;
  j["error_over"] = {{"P_N", {e.scene.P_min, e.scene.P_max}}, {"twist_rad", {0.0, e.scene.twist_max}},
                     {"omega_rad_s", 0.0}, {"contact", "fruit-fruit"}, {"R_m", e.scene.R}};
  json cands = json::array();
  for (std::size_t i = 0; i < e.candidates.size(); ++i) {
    const Candidate& k = e.candidates[i];
    cands.push_back({{"law", LawName(k.kind)}, {"available", static_cast<bool>(e.available[i])},
                     {"max_rel_error", k.max_rel_error}, {"within_tolerance", k.within_tolerance},
                     {"worst_at", {{"P_N", k.worst_P}, {"twist_rad", k.worst_twist}}},
                     {"stiffness_ratio", {k.stiffness_ratio_min, k.stiffness_ratio_max}},
                     {"slip_rel_error", k.slip_rel_error}, {"claims_slip_torque", k.claims_slip_torque},
                     {"parameters", LawParameters(e, k)}});
  }
  j["candidates"] = cands;
  const Contact& c = e.contact;
  j["contact"] = {{"G_pair_Pa", c.G}, {"eta_pair_Pa_s", c.eta}, {"R_rel_m", c.R_rel}, {"Estar_Pa", c.Estar},
                  {"a_m", {c.ContactRadius(e.scene.P_min), c.ContactRadius(e.scene.P_max)}}};
  j["source"] = {{"kind", e.fit.kind}, {"path", e.fit.source}, {"status", e.fit.status}, {"samples", e.fit.samples}};
  if (!e.fit.reason.empty()) j["source"]["reason"] = e.fit.reason;
  j["notes"] = e.notes;
  j["not_from_the_fit"] = {"normal damping (restitution)", "tangential damping ratio"};
  return j.dump(2) + "\n";
}

}  // namespace twistfit::dem
