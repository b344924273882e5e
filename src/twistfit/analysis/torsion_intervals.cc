#include "twistfit/analysis/torsion_intervals.h"

#include <cmath>

namespace twistfit::analysis {

WaldCheck CheckWald(const fit::FitResult& r, const std::function<double(const std::vector<double>&)>& sse) {
  WaldCheck w;
  const std::size_t np = r.parameters.size();
  if (r.covariance.size() != np * np || r.t_quantile <= 0 || r.s2 <= 0) return w;
  // Under the AR(1) correction the intervals are inflated by n/n_eff (conservative: coverage
  // study) and reach far out; their ends are not a test of the i.i.d. quadratic approximation.
  if (r.residual_diagnostics.correction != fit::Correction::kNone) return w;
  std::vector<double> theta(np);
  for (std::size_t j = 0; j < np; ++j) {
    const auto s = r.parameters[j].status;
    if (s == fit::ParameterStatus::kPrior || s == fit::ParameterStatus::kAtBound) return w;
    theta[j] = r.parameters[j].value;
  }
  const double threshold = r.t_quantile * r.t_quantile * r.residual_diagnostics.covariance_inflation * r.s2;
  for (std::size_t j = 0; j < np; ++j) {
    const fit::ParameterResult& p = r.parameters[j];
    const double cjj = r.covariance[j * np + j];
    if (p.status != fit::ParameterStatus::kFree || !(cjj > 0)) continue;
    w.ran = true;
    for (const double side : {-1.0, 1.0}) {
      std::vector<double> th = theta;
      for (std::size_t k = 0; k < np; ++k) th[k] += side * r.t_quantile * r.covariance[k * np + j] / std::sqrt(cjj);
      // Positive parameters (every one but the torque offsets and turning-point moments, which
      // the caller names torque*): an end at or below 0 is outside the domain.
      bool inside = true;
      for (std::size_t k = 0; k < np; ++k)
        if (r.parameters[k].name.rfind("torque", 0) != 0 && r.parameters[k].status == fit::ParameterStatus::kFree && !(th[k] > 0))
          inside = false;
      const double s = inside ? sse(th) : NAN;
      const double rise = std::isfinite(s) ? (s - r.sse) / threshold : 0.0;
      if (rise < w.min_rise) w.min_rise = rise, w.parameter = p.name;
      if (rise < kMinWaldRise && (w.off_parameters.empty() || w.off_parameters.back() != p.name))
        w.off_parameters.push_back(p.name);
    }
  }
  return w;
}

}  // namespace twistfit::analysis
