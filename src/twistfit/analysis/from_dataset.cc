#include "twistfit/analysis/from_dataset.h"

#include <cmath>
#include <type_traits>
#include <utility>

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

namespace {

// One implementation for both overloads: StepT is `const io::Step` (the channels are copied) or
// `io::Step` (moved out: the caller gave the Dataset away; at 1e5 points that saves five 0.8 MB
// copies and their fresh pages).
template <class StepT>
TorsionTest MakeTest(const io::Dataset& ds, StepT& step, std::optional<double> P_override) {
  const auto take = [](auto& v) {
    if constexpr (std::is_const_v<StepT>) return v;
    else return std::move(v);
  };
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
  t.time_s = take(step.time_s);
  t.beta_rad = take(step.angle_rad);
  t.torque_Nm = take(step.torque_Nm);
  t.omega_rad_s = take(step.angular_velocity_rad_s);
  if (t.omega_rad_s.empty()) t.omega_rad_s.assign(t.beta_rad.size(), 0.0);
  if (P_override) {
    t.P_N.assign(t.beta_rad.size(), *P_override);
    t.P_channel_N = take(step.normal_force_N);
  } else {
    t.P_N = take(step.normal_force_N);
  }
  return t;
}

template <class DatasetT>  // const io::Dataset or io::Dataset (see MakeTest)
std::vector<TorsionTest> MakeTests(DatasetT& ds, const std::string& step, std::optional<double> P_override) {
  std::vector<TorsionTest> out;
  if (!step.empty()) {
    const io::Step* s = io::FindStep(ds, step);
    if (!s) throw UsageError("--step " + step + ": no such step in " + ds.path + " (see twistfit inspect)");
    out.push_back(MakeTest(ds, ds.steps[static_cast<std::size_t>(s - ds.steps.data())], P_override));
    return out;
  }
  const io::Step* short_step = nullptr;  // the longest step with angle and torque but too few rows
  for (auto& s : ds.steps) {
    if (s.angle_rad.empty() || s.torque_Nm.empty()) continue;
    if (s.rows >= kMinPoints) out.push_back(MakeTest(ds, s, P_override));
    else if (!short_step || s.rows > short_step->rows) short_step = &s;
  }
  if (out.empty() && short_step) TooFewPoints(ds, *short_step);
  if (out.empty())
    throw InputError({ds.path, 0, 0}, "expected a step with twist angle and torque, found none (see twistfit inspect)");
  return out;
}

}  // namespace

TorsionTest TestFromStep(const io::Dataset& ds, const io::Step& step, std::optional<double> P_override) {
  return MakeTest(ds, step, P_override);
}

std::vector<TorsionTest> TestsFromDataset(const io::Dataset& ds, const std::string& step,
                                          std::optional<double> P_override) {
  return MakeTests(ds, step, P_override);
}

std::vector<TorsionTest> TestsFromDataset(io::Dataset&& ds, const std::string& step,
                                          std::optional<double> P_override) {
  return MakeTests(ds, step, P_override);
}

}  // namespace twistfit::analysis
