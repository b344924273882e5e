// fit_verdict.h — is a fit of data with a known truth right, wrong, or silently wrong? (issue 8)
// Shared by the stability map (apps/studies/stability_map.cc) and the regression tests
// (tests/analysis/test_stability_regressions.cc), so that both judge a fit by the same rule:
//   far miss:      an interval [lo, hi] of mu, G or eta with truth < lo - (hi - lo) or
//                  truth > hi + (hi - lo) (misses by more than two half-widths), or reversed;
//   silent wrong:  status "ok", no warning, and (a far miss, or fewer than 80 % of the points
//                  used, or wrong physics: no truth exists, so any quiet ok);
//   ok but wrong:  status "ok" (with or without warnings) and a far miss (wrong physics: any ok).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/model/torsion.h"

namespace twistfit::testing {

struct Verdict {
  static constexpr int kNumQ = 3;
  static constexpr const char* kName[kNumQ] = {"mu", "G", "eta"};
  enum Cover : signed char { kNoInterval = -1, kMiss = 0, kCovered = 1 };
  std::string status;
  bool warned = false;
  double used = 1;  // fraction of the tests' points fitted
  double est[kNumQ] = {NAN, NAN, NAN}, lo[kNumQ] = {NAN, NAN, NAN}, hi[kNumQ] = {NAN, NAN, NAN};
  signed char cover[kNumQ] = {kNoInterval, kNoInterval, kNoInterval};
  bool far_miss[kNumQ] = {false, false, false};

  bool any_far_miss() const { return far_miss[0] || far_miss[1] || far_miss[2]; }
  bool quiet_ok() const { return status == "ok" && !warned; }
  bool silent_wrong(bool wrong_physics) const { return quiet_ok() && (wrong_physics || any_far_miss() || used < 0.8); }
  bool ok_but_wrong(bool wrong_physics) const { return status == "ok" && (wrong_physics || any_far_miss()); }
  // One line for a failure message.
  std::string Describe() const {
    std::string s = "status " + status + (warned ? " (warned)" : " (no warning)");
    for (int q = 0; q < kNumQ; ++q)
      s += std::string(", ") + kName[q] + " " + std::to_string(est[q]) + " [" + std::to_string(lo[q]) + ", " +
           std::to_string(hi[q]) + "]" + (far_miss[q] ? " FAR" : "");
    return s + ", points used " + std::to_string(100 * used) + " %";
  }
};

inline Verdict Judge(const analysis::TorsionFitResult& r, const std::vector<analysis::TorsionTest>& tests,
                     const model::Params& truth) {
  Verdict v;
  v.status = analysis::ToString(r.status);
  v.warned = !r.warnings.empty();
  std::size_t total = 0, used = 0;
  for (const auto& t : tests) total += t.beta_rad.size();
  for (std::size_t k : r.points_per_test) used += k;
  v.used = total > 0 ? static_cast<double>(used) / static_cast<double>(total) : 0;
  const double t_of[Verdict::kNumQ] = {truth.mu, truth.G, truth.eta};
  for (int q = 0; q < Verdict::kNumQ; ++q) {
    const fit::ParameterResult* p = nullptr;
    for (const auto& pr : r.core.parameters)
      if (pr.name == Verdict::kName[q]) p = &pr;
    if (!p) continue;
    v.est[q] = p->value;
    if (!p->ci) continue;
    const double lo = p->ci->lower, hi = p->ci->upper, w = hi - lo, t = t_of[q];
    v.lo[q] = lo, v.hi[q] = hi;
    v.cover[q] = t >= lo && t <= hi ? Verdict::kCovered : Verdict::kMiss;
    v.far_miss[q] = t < lo - w || t > hi + w || !(lo <= hi);
  }
  return v;
}

}  // namespace twistfit::testing
