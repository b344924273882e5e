// Residual diagnostics (formulas in least_squares.h).
#include <algorithm>
#include <cmath>
#include <vector>

#include "twistfit/fit/least_squares.h"

namespace twistfit::fit {
namespace {
// True when index i starts a segment (so the pair (i-1, i) straddles a boundary).
class SegmentCursor {
 public:
  explicit SegmentCursor(const std::vector<int>& starts) : starts_(starts) {}
  bool StartsAt(std::size_t i) {
    while (k_ < starts_.size() && static_cast<std::size_t>(starts_[k_]) < i) ++k_;
    return k_ < starts_.size() && static_cast<std::size_t>(starts_[k_]) == i;
  }

 private:
  const std::vector<int>& starts_;
  std::size_t k_ = 0;
};
}  // namespace

double DurbinWatson(const std::vector<double>& r, const std::vector<int>& segment_starts) {
  if (r.size() < 2) return 0;
  double num = 0, den = 0;
  SegmentCursor seg(segment_starts);
  for (std::size_t i = 0; i < r.size(); ++i) {
    den += r[i] * r[i];
    if (i > 0 && !seg.StartsAt(i)) num += (r[i] - r[i - 1]) * (r[i] - r[i - 1]);
  }
  return den > 0 ? num / den : 0;
}

double Lag1Autocorrelation(const std::vector<double>& r, const std::vector<int>& segment_starts) {
  if (r.size() < 2) return 0;
  double mean = 0;
  for (double v : r) mean += v;
  mean /= static_cast<double>(r.size());
  double num = 0, den = 0;
  SegmentCursor seg(segment_starts);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double d = r[i] - mean;
    den += d * d;
    if (i > 0 && !seg.StartsAt(i)) num += d * (r[i - 1] - mean);
  }
  return den > 0 ? num / den : 0;
}

JacobianCheck CheckJacobian(const Model& model, const std::vector<double>& params,
                            const std::vector<double>& scales, double rel_step) {
  JacobianCheck out;
  const int n = model.num_residuals, p = model.num_params;
  if (static_cast<int>(params.size()) != p || n < 1 || !model.eval) return out;
  std::vector<double> r(n), rp(n), rm(n), J(static_cast<std::size_t>(n) * p, 0.0);
  if (!model.eval(params.data(), r.data(), J.data())) return out;
  std::vector<double> t = params;
  for (int j = 0; j < p; ++j) {
    const double sc = scales.empty() ? 1.0 : std::abs(scales[j]);
    const double h = rel_step * std::max(std::abs(params[j]), 1e-300 + sc);
    t[j] = params[j] + h;
    if (!model.eval(t.data(), rp.data(), nullptr)) return out;
    t[j] = params[j] - h;
    if (!model.eval(t.data(), rm.data(), nullptr)) return out;
    t[j] = params[j];
    double fd_max = 0, err_max = 0;
    int row = 0;
    for (int i = 0; i < n; ++i) {
      const double fd = (rp[i] - rm[i]) / (2 * h);
      fd_max = std::max(fd_max, std::abs(fd));
      const double e = std::abs(J[static_cast<std::size_t>(j) * n + i] - fd);
      if (e > err_max) err_max = e, row = i;
    }
    const double rel = fd_max > 0 ? err_max / fd_max : (err_max > 0 ? err_max : 0.0);
    if (rel > out.max_error || out.worst_col < 0) {
      out.max_error = rel;
      out.worst_row = row;
      out.worst_col = j;
    }
  }
  out.evaluated = true;
  return out;
}

}  // namespace twistfit::fit
