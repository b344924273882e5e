// twistfit/analysis/torsion_starts.h — internal to analysis (torsion_fit.cc): where a torsion
// fit starts, and which tests carry a torque zero offset. Formulas from the model's limits
// (torsion_fit.h, ../shared/docs/model.md): the full-slip torque 3 pi mu P a / 16 and the
// initial stiffness 16 G a^3 / 3.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "twistfit/analysis/branches.h"
#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::analysis {

struct Starts {
  double mu, G, eta, a;
  double jump_share = 0;  // the torque at the start of the branch over the plateau (a viscous jump)
};

// Start values from the data: the plateau gives mu a, the initial slope G a^3, the torque at the
// start of the branch (the viscous jump) eta.
Starts DataStarts(const TestSeries& b, double a_ref, const std::optional<HertzTie>& hertz);

// The torque zero offset (--torque-offset, torsion_fit.h): which tests carry it as a parameter.
// auto: a test that starts at rest (not at a turning point) gets a free offset where its data
// tell it apart from the viscous jump and mu: points recorded at rest before the twist (the
// model is 0 there), a static test (no viscous term), or a turning point (the viscous moment
// changes sign with the twist rate, the offset does not). Otherwise (a constant-rate record that
// starts with the motion) the offset trades against eta and mu along a valley the intervals do
// not see: it is left out and the warning says that it enters mu one to one. fixed: every such
// test, held at the value. A record that starts at a turning point has its constant in torque0.
struct OffsetPlan {
  std::vector<char> on;  // per test: the offset is a parameter
  std::string note;      // for the model reason: which tests, and what determines it
};
OffsetPlan OffsetDetermined(const std::vector<TestSeries>& branches, TorsionFitOptions::Offset mode,
                            std::vector<std::string>& warnings);

}  // namespace twistfit::analysis
