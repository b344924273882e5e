// twistfit/fit/internal.h — private helpers of the fit layer (not installed, not for callers).
#pragma once

#include <cstdint>

namespace twistfit::fit::internal {

// Standard normal quantile (GSL gsl_cdf_ugaussian_Pinv); 0 < p < 1, else NaN.
double NormalQuantile(double p);

// A small portable PRNG (splitmix64 seeding a xoshiro256**): the same seed gives the same
// stream on every platform and standard library (unlike std:: distributions).
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t Next();
  double Uniform();                     // [0, 1)
  std::uint64_t Below(std::uint64_t n);  // [0, n), n > 0
  double Normal();                      // N(0, 1), Box-Muller

 private:
  std::uint64_t s_[4];
  bool have_spare_ = false;
  double spare_ = 0;
};

}  // namespace twistfit::fit::internal
