// The dot products of the compressed cost function in one pass (gram.h).
#include "twistfit/fit/gram.h"
#include "twistfit/common/cpu.h"

namespace twistfit::fit::internal {
namespace {

typedef double V2 __attribute__((vector_size(16)));
typedef double V4 __attribute__((vector_size(32)));

// Pair q of the M (M + 3)/2 dot products: a[q] . b[q], ordered (c_k . s, then c_k . c_l for
// l <= k) for each k in turn. The four running sums of a pair are kept as 4/W vectors V of W
// lanes (two V2 in the portable copy: Eigen's two packets; one V4 with AVX2), lane j of vector p
// holding rows i = p W + j mod 4: the same additions whatever W.
template <class V, int M>
inline __attribute__((always_inline)) void GramBody(const double* const* c, const double* s, std::size_t n,
                                                    double* cs, double* cc) {
  constexpr int K = M + M * (M + 1) / 2;
  constexpr int W = sizeof(V) / sizeof(double), P = 4 / W;
  const double* a[K];
  const double* b[K];
  for (int k = 0, q = 0; k < M; ++k) {
    a[q] = c[k], b[q] = s, ++q;
    for (int l = 0; l <= k; ++l) a[q] = c[k], b[q] = c[l], ++q;
  }
  double dot[K];
  if (n >= 4) {
    V acc[K][P];
    for (int q = 0; q < K; ++q)
      for (int p = 0; p < P; ++p) {
        V x, y;
        __builtin_memcpy(&x, a[q] + p * W, sizeof x), __builtin_memcpy(&y, b[q] + p * W, sizeof y);
        acc[q][p] = x * y;
      }
    const std::size_t e2 = n - n % 4;
    for (std::size_t i = 4; i < e2; i += 4)
      for (int q = 0; q < K; ++q)
        for (int p = 0; p < P; ++p) {
          V x, y;
          __builtin_memcpy(&x, a[q] + i + p * W, sizeof x), __builtin_memcpy(&y, b[q] + i + p * W, sizeof y);
          acc[q][p] += x * y;
        }
    for (int q = 0; q < K; ++q) {
      double lane[4];
      __builtin_memcpy(lane, acc[q], sizeof lane);
      double r0 = lane[0] + lane[2], r1 = lane[1] + lane[3];
      if (n % 4 >= 2) r0 += a[q][e2] * b[q][e2], r1 += a[q][e2 + 1] * b[q][e2 + 1];
      dot[q] = r0 + r1;
      if (n % 2) dot[q] += a[q][n - 1] * b[q][n - 1];
    }
  } else {
    for (int q = 0; q < K; ++q) {
      dot[q] = a[q][0] * b[q][0];
      for (std::size_t i = 1; i < n; ++i) dot[q] += a[q][i] * b[q][i];
    }
  }
  for (int k = 0, q = 0; k < M; ++k) {
    cs[k] = dot[q++];
    for (int l = 0; l <= k; ++l) cc[k * M + l] = dot[q++];
  }
}

template <int M>
void GramPortable(const double* const* c, const double* s, std::size_t n, double* cs, double* cc) {
  GramBody<V2, M>(c, s, n, cs, cc);
}
#if defined(__x86_64__) || defined(__i386__)
#define TWISTFIT_GRAM_AVX2 1
template <int M>
__attribute__((target("avx2"))) void GramAvx2(const double* const* c, const double* s, std::size_t n, double* cs,
                                              double* cc) {
  GramBody<V4, M>(c, s, n, cs, cc);
}
#endif

template <int M>
void Gram(const double* const* c, const double* s, std::size_t n, double* cs, double* cc, bool portable_only) {
#ifdef TWISTFIT_GRAM_AVX2
  if (CpuHas(CpuFeature::kAvx2) && !portable_only) return GramAvx2<M>(c, s, n, cs, cc);
#else
  (void)portable_only;
#endif
  GramPortable<M>(c, s, n, cs, cc);
}

}  // namespace

bool GramDots(const double* const* c, int m, const double* s, std::size_t n, double* cs, double* cc,
              bool portable_only) {
  if (n == 0) return false;
  switch (m) {
    case 1: return Gram<1>(c, s, n, cs, cc, portable_only), true;
    case 2: return Gram<2>(c, s, n, cs, cc, portable_only), true;
    case 3: return Gram<3>(c, s, n, cs, cc, portable_only), true;
    case 4: return Gram<4>(c, s, n, cs, cc, portable_only), true;
    case 5: return Gram<5>(c, s, n, cs, cc, portable_only), true;
    case 6: return Gram<6>(c, s, n, cs, cc, portable_only), true;
    default: return false;
  }
}

}  // namespace twistfit::fit::internal
