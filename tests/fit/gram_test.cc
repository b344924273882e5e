// Protects fit/gram.h: the one-pass dot products of the compressed cost function (solve.cc's
// CholeskyCompress) give, bit for bit, what Eigen's dot product gave there before (in the
// portable build, whose Eigen sums with two-double packets: the order gram.h reproduces), for
// every m in 1..6 and row counts of every remainder mod 4 (1 .. 13, 1000 .. 1003), in both the
// AVX2 and the portable copy of its loop. Columns of mixed signs and magnitudes (1e-8 .. 1e8), so
// that another summation order shows in the last bits.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "twistfit/fit/gram.h"

namespace twistfit::fit::internal {
namespace {

TEST(GramDots, EqualsEigensDotBitForBit) {
#if defined(EIGEN_VECTORIZE_AVX) || !defined(EIGEN_VECTORIZE_SSE2)
  GTEST_SKIP() << "Eigen does not sum with two-double packets in this build: the order differs by design";
#endif
  std::mt19937_64 g(20261216);
  std::uniform_real_distribution<double> u(-1, 1), ex(-8, 8);
  std::vector<std::size_t> sizes;
  for (std::size_t n = 1; n <= 13; ++n) sizes.push_back(n);
  for (std::size_t n = 1000; n <= 1003; ++n) sizes.push_back(n);
  int compared = 0;
  for (const std::size_t n : sizes)
    for (int m = 1; m <= kGramMaxColumns; ++m)
      for (const bool portable : {false, true}) {
        Eigen::MatrixXd J(static_cast<Eigen::Index>(n), m);
        Eigen::VectorXd s(static_cast<Eigen::Index>(n));
        for (Eigen::Index i = 0; i < J.size(); ++i) J.data()[i] = u(g) * std::pow(10.0, ex(g));
        for (Eigen::Index i = 0; i < s.size(); ++i) s[i] = u(g) * std::pow(10.0, ex(g));
        const double* cols[kGramMaxColumns];
        for (int k = 0; k < m; ++k) cols[k] = J.col(k).data();
        double cs[kGramMaxColumns], cc[kGramMaxColumns * kGramMaxColumns];
        ASSERT_TRUE(GramDots(cols, m, s.data(), n, cs, cc, portable));
        const auto col = [&](int k) { return Eigen::Map<const Eigen::VectorXd>(J.col(k).data(), static_cast<Eigen::Index>(n)); };
        for (int k = 0; k < m; ++k) {
          EXPECT_EQ(cs[k], col(k).dot(s.head(static_cast<Eigen::Index>(n)))) << "n " << n << ", m " << m << ", c_" << k << " . s"
                                                                              << (portable ? " (portable)" : "");
          for (int l = 0; l <= k; ++l)
            EXPECT_EQ(cc[k * m + l], col(k).dot(col(l))) << "n " << n << ", m " << m << ", c_" << k << " . c_" << l
                                                          << (portable ? " (portable)" : "");
          ++compared;
        }
      }
  EXPECT_GT(compared, 0);
  double cs[1], cc[1];
  const double* none[1] = {nullptr};
  EXPECT_FALSE(GramDots(none, kGramMaxColumns + 1, nullptr, 10, cs, cc));  // the caller falls back to Eigen
}

}  // namespace
}  // namespace twistfit::fit::internal
