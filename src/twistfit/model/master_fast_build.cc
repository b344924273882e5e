// BuildFastTable: the `fast` evaluator's coefficients from the extended-precision exact curve
// (see master_fast_internal.h). Run by the generator at build time and by the test that checks
// the embedded table; not by the evaluator.
#include "master_fast_internal.h"
#include "master_internal.h"

namespace twistfit::model::internal {

FastTable BuildFastTable() {
  using LD = long double;
  constexpr LD kPi = 3.141592653589793238462643383279502884L;
  constexpr int kN = kFastN;
  constexpr double kWidth = 1.0 / kFastInvWidth;
  FastTable t{};
  for (int p = 0; p < kFastPieces; ++p) {
    const LD center = (p + 0.5L) * kWidth, half = 0.5L * kWidth;
    LD v[kN][4];
    for (int j = 0; j < kN; ++j) {
      const LD node = std::cos(kPi * (j + 0.5L) / kN);
      const LD x = center + half * node;
      ExactMasterExtended(x, v[j]);
      if (p == 0) v[j][0] /= x;  // nodes are interior: x > 0
    }
    for (int q = 0; q < 4; ++q) {
      // Chebyshev coefficients at the Chebyshev nodes, then T_k -> monomials in t
      // (in extended precision; the coefficients decay fast, so the conversion is benign).
      LD cheb[kN];
      for (int k = 0; k < kN; ++k) {
        LD s = 0;
        for (int j = 0; j < kN; ++j) s += v[j][q] * std::cos(kPi * k * (j + 0.5L) / kN);
        cheb[k] = s * 2.0L / kN / (k == 0 ? 2 : 1);
      }
      LD mono[kN] = {}, tkm1[kN] = {}, tk[kN] = {}, tkp1[kN];
      tkm1[0] = 1;  // T_0
      tk[1] = 1;    // T_1
      mono[0] += cheb[0];
      if (kN > 1) mono[1] += cheb[1];
      for (int k = 2; k < kN; ++k) {
        for (int i = 0; i < kN; ++i) tkp1[i] = (i > 0 ? 2 * tk[i - 1] : 0) - tkm1[i];
        for (int i = 0; i < kN; ++i) {
          mono[i] += cheb[k] * tkp1[i];
          tkm1[i] = tk[i];
          tk[i] = tkp1[i];
        }
      }
      // Whole-vector stores through a plain array: a subscript on a conditional of two vector
      // lvalues lost a store under -fsanitize=address with GCC 12.
      for (int k = 0; k < kN; ++k) {
        V4& lane = t.piece[p].c[k];
        double tmp[4] = {lane[0], lane[1], lane[2], lane[3]};
        tmp[q] = static_cast<double>(mono[k]);
        lane = V4{tmp[0], tmp[1], tmp[2], tmp[3]};
      }
    }
  }
  return t;
}

}  // namespace twistfit::model::internal
