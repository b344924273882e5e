// Residual diagnostics (formulas in least_squares.h).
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

}  // namespace twistfit::fit
