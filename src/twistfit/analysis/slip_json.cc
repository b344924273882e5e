// The `slip` JSON report (../shared/docs/cli.md). Never NaN: an absent quantity is an absent key.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "twistfit/analysis/slip.h"

namespace twistfit::analysis {
namespace {

using Json = nlohmann::ordered_json;

// "ci95" at 0.95, "ci90" at 0.9, "ci99.9" at 0.999 (../shared/docs/cli.md).
std::string CiKey(double level) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "ci%.10g", level * 100);
  return buf;
}

Json Value(const SlipValue& v, double level) {
  Json j;
  if (std::isfinite(v.value)) j["value"] = v.value;
  if (v.sd > 0 && std::isfinite(v.sd)) j["sd"] = v.sd;
  if (v.has_interval) {
    j[CiKey(level)] = {v.lo, v.hi};
    if (v.dof < 1e299) j["dof"] = v.dof;
  }
  return j;
}

Json WindowJson(const SlipWindow& w) {
  Json j;
  j["start_rad"] = w.start_rad;
  j["end_rad"] = w.end_rad;
  if (w.start_s) j["start_s"] = *w.start_s;
  if (w.end_s) j["end_s"] = *w.end_s;
  j["points"] = w.points;
  j["first_index"] = w.first;
  j["last_index"] = w.last;
  j["automatic"] = w.automatic;
  j["x_start"] = w.x_start;
  j["x_end"] = w.x_end;
  j["plateau_deficit_start"] = w.deficit_start;
  j["plateau_correction"] = w.correction;
  j["slope_Nm_per_rad"] = w.slope_Nm_per_rad;
  j["slope_upper_Nm_per_rad"] = w.slope_upper;
  j["stick_ratio_upper"] = w.stick_ratio_upper;
  return j;
}

// The keys of one repeat (also the top level of a single-test report).
void PutRepeat(Json& j, const SlipRepeat& r, double level) {
  const bool ok = r.status == "ok";
  if (r.window && ok) j["mu"] = Value(r.mu, level);
  if (r.window && !ok) {
    j["mu_window"] = Value(r.mu, level);
    j["mu_window"]["note"] = "mean over a window that is not in full slip: not a sliding-friction coefficient";
  }
  if (r.mu_static) j["mu_static"] = Value(*r.mu_static, level);
  if (r.window) j["torque_slip_Nm"] = Value(r.torque_slip, level);
  if (r.torque_peak) j["torque_peak_Nm"] = Value(*r.torque_peak, level);
  j["P_N"] = Value(r.P, level);
  j["P_N"]["source"] = r.P_source;
  j["a_m"] = Value(r.a, level);
  j["a_m"]["source"] = r.a_source;
  if (r.window) j["window"] = WindowJson(*r.window);
  if (r.window) {
    const SlipBudget& b = r.budget;
    j["uncertainty_budget"] = {{"torque", b.torque}, {"torque_offset", b.torque_offset},
                               {"plateau_correction", b.plateau_correction}, {"P", b.P}, {"a", b.a}};
    if (!b.dominant.empty()) j["uncertainty_budget"]["dominant"] = b.dominant;
  }
  j["torque_offset_Nm"] = r.torque_offset.value;
  j["torque_offset"] = Value(r.torque_offset, level);
  j["torque_offset"]["source"] = r.torque_offset_source;
  j["torque_offset"]["points"] = r.torque_offset_points;
  if (r.twist_scale_rad > 0) j["twist_scale_rad"] = r.twist_scale_rad;
  j["twist_sign"] = r.sign;
  if (r.window) j["residuals"] = {{"lag1_autocorrelation", r.lag1_autocorrelation}, {"effective_points", r.effective_points}};
  j["branch"] = {{"first_index", r.branch_first}, {"last_index", r.branch_last}};
  if (r.extrapolated) {
    Json x;
    x["mu"] = Value(r.extrapolated->mu, level);
    x["torque_max_Nm"] = Value(r.extrapolated->torque_max, level);
    x["fit_status"] = r.extrapolated->fit_status;
    x["note"] = r.extrapolated->note;
    j["extrapolated"] = x;
  }
}

}  // namespace

Json ToJson(const SlipResult& r, const std::vector<std::string>& files) {
  Json j;
  j["schema"] = "twistfit.slip/1";
  j["files"] = files;
  j["status"] = r.status;
  j["warnings"] = r.warnings;
  j["level"] = r.level;
  if (r.repeats.size() == 1) {
    PutRepeat(j, r.repeats.front(), r.level);
  } else if (r.mean) {
    j["mu"] = Value(r.mean->mu, r.level);
    j["mu"]["sd_between_repeats"] = r.mean->sd;
    j["mu"]["n"] = r.mean->n;
    if (r.mean->mu_static) j["mu_static"] = Value(*r.mean->mu_static, r.level);
    j["uncertainty_budget"] = {{"between_repeats", r.mean->share_between}, {"a", r.mean->share_a},
                               {"dominant", r.mean->share_between >= r.mean->share_a ? "between_repeats" : "a"}};
  }
  Json reps = Json::array();
  for (const auto& rep : r.repeats) {
    Json q;
    q["source"] = rep.source;
    q["status"] = rep.status;
    q["warnings"] = rep.warnings;
    PutRepeat(q, rep, r.level);
    reps.push_back(q);
  }
  j["repeats"] = reps;
  return j;
}

}  // namespace twistfit::analysis
