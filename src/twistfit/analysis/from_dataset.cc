#include "twistfit/analysis/from_dataset.h"

#include <cmath>

#include "twistfit/common/error.h"
#include "twistfit/io/reader.h"

namespace twistfit::analysis {
namespace {
constexpr std::size_t kMinPoints = 5;  // more points than the 4 parameters of the model

[[noreturn]] void TooFewPoints(const io::Dataset& ds, const io::Step& s) {
  throw InputError({ds.path, 0, 0}, "step " + std::to_string(s.index) + " (" + s.name + "): " + std::to_string(s.rows) +
                                        (s.rows == 1 ? " point" : " points") + "; at least " +
                                        std::to_string(kMinPoints) + " are needed");
}
}  // namespace

TorsionTest TestFromStep(const io::Dataset& ds, const io::Step& step, std::optional<double> P_override) {
  const std::string where = ds.path + " step " + std::to_string(step.index) + " (" + step.name + ")";
  if (step.angle_rad.empty())
    throw InputError({ds.path, 0, 0}, "step " + std::to_string(step.index) + " (" + step.name +
                                          "): expected a twist-angle column (Displacement, Angle, Deflection angle, ...), found none; name it with --angle-column");
  if (step.torque_Nm.empty())
    throw InputError({ds.path, 0, 0}, "step " + std::to_string(step.index) + " (" + step.name +
                                          "): expected a torque column, found none; name it with --torque-column");
  if (step.normal_force_N.empty() && !P_override)
    throw InputError({ds.path, 0, 0}, "step " + std::to_string(step.index) + " (" + step.name +
                                          "): no normal-force column; give the load with --P (e.g. --P 20N)");
  if (step.rows < kMinPoints) TooFewPoints(ds, step);
  TorsionTest t;
  t.source = where;
  t.file = ds.path;
  t.step_index = step.index;
  t.step_name = step.name;
  t.P_source = P_override ? "option" : "channel";
  t.omega_source = step.angular_velocity_rad_s.empty() ? "none" : step.angular_velocity_derived ? "derived" : "channel";
  t.time_s = step.time_s;
  t.beta_rad = step.angle_rad;
  t.torque_Nm = step.torque_Nm;
  t.omega_rad_s = step.angular_velocity_rad_s;
  if (t.omega_rad_s.empty()) t.omega_rad_s.assign(t.beta_rad.size(), 0.0);
  t.P_N = P_override ? std::vector<double>(t.beta_rad.size(), *P_override) : step.normal_force_N;
  if (P_override) t.P_channel_N = step.normal_force_N;
  return t;
}

std::vector<TorsionTest> TestsFromDataset(const io::Dataset& ds, const std::string& step,
                                          std::optional<double> P_override) {
  std::vector<TorsionTest> out;
  if (!step.empty()) {
    const io::Step* s = io::FindStep(ds, step);
    if (!s) throw UsageError("--step " + step + ": no such step in " + ds.path + " (see twistfit inspect)");
    out.push_back(TestFromStep(ds, *s, P_override));
    return out;
  }
  const io::Step* short_step = nullptr;  // the longest step with angle and torque but too few rows
  for (const auto& s : ds.steps) {
    if (s.angle_rad.empty() || s.torque_Nm.empty()) continue;
    if (s.rows >= kMinPoints) out.push_back(TestFromStep(ds, s, P_override));
    else if (!short_step || s.rows > short_step->rows) short_step = &s;
  }
  if (out.empty() && short_step) TooFewPoints(ds, *short_step);
  if (out.empty())
    throw InputError({ds.path, 0, 0}, "expected a step with twist angle and torque, found none (see twistfit inspect)");
  return out;
}

}  // namespace twistfit::analysis
