// The `fast` evaluator: piecewise Chebyshev interpolants of the exact curve in x.
//
// 52 pieces of width 1/16 cover [0, 3.25]; each holds degree-11 interpolants (at Chebyshev
// nodes, stored as monomials in the local variable) of f (as f/x on the first piece, so that f
// keeps its relative accuracy as x -> 0), f', f'' and kp. Within a piece kp changes by less than
// a factor e^(pi/12) ~ 1.3, so the interpolants keep relative accuracy in f' and kp even where
// they decay exponentially. The coefficients are computed once (thread-safe static) from the
// extended-precision exact curve and rounded once to double; this costs ~0.5 ms at first use.
// Beyond x = 3.25 f equals 3 pi/16 to double precision and kp follows the full-slip asymptote
//   kp = 4 exp(-L),  L = L0 (1 + q0/4),  L0 = 1 + 4 pi x/3,  q0 = 16 exp(-2 L0)
// (from K - E = (1 - kp^2/4) ln(4/kp) - 1 + O(kp^4 ln kp), DLMF 19.12.1-2): relative error of
// the neglected term < 1e-20 there.
#include <array>
#include <limits>
#include <cmath>
#include <numbers>

#include "master_internal.h"

namespace twistfit::model::internal {
namespace {

constexpr double kInvWidth = 16;
constexpr int kPieces = static_cast<int>(3.25 * kInvWidth);

constexpr double kWidth = 1.0 / kInvWidth;
constexpr double kFastMaxX = kPieces * kWidth;  // 3.25; beyond, f = 3 pi/16 in double
constexpr int kDegree = 11;
constexpr int kN = kDegree + 1;

// Two lanes per vector (GCC/Clang vector extension = one SSE2 register in the portable build):
// lo = {f (f/x on the first piece), f'}, hi = {f'', kp}.
typedef double V2 __attribute__((vector_size(16)));

struct Piece {
  V2 lo[kN], hi[kN];  // monomial coefficients in the local variable t in [-1, 1]
};

struct Table {
  std::array<Piece, kPieces> piece;
};

Table Build() {
  using LD = long double;
  constexpr LD kPi = 3.141592653589793238462643383279502884L;
  Table t{};
  for (int p = 0; p < kPieces; ++p) {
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
      // Plain element stores: a subscript on a conditional of two vector lvalues lost the
      // store to hi[k][0] under -fsanitize=address with GCC 12.
      for (int k = 0; k < kN; ++k) {
        V2& lane = q < 2 ? t.piece[p].lo[k] : t.piece[p].hi[k];
        double tmp[2] = {lane[0], lane[1]};
        tmp[q % 2] = static_cast<double>(mono[k]);
        lane = V2{tmp[0], tmp[1]};
      }
    }
  }
  return t;
}

const Table& GetTable() {
  static const Table table = Build();
  return table;
}

// Estrin's scheme: the same polynomial as Horner with a dependency chain of depth log2(n)
// instead of n, so consecutive points overlap in the pipeline.
inline V2 Estrin(const V2* c, double t, double t2, double t4, double t8) {
  static_assert(kN == 12, "Estrin below is written for 12 coefficients");
  const V2 p01 = c[0] + c[1] * t, p23 = c[2] + c[3] * t, p45 = c[4] + c[5] * t;
  const V2 p67 = c[6] + c[7] * t, p89 = c[8] + c[9] * t, pab = c[10] + c[11] * t;
  const V2 p03 = p01 + p23 * t2, p47 = p45 + p67 * t2, p8b = p89 + pab * t2;
  return (p03 + p47 * t4) + p8b * t8;
}

}  // namespace

inline MasterPoint FastMasterInline(double x) {
  if (x < kFastMaxX) {
    const Table& tab = GetTable();
    const int p = static_cast<int>(x * kInvWidth);
    // Local variable in [-1, 1] (x*16 and the subtraction are exact). No std::fma: without an
    // FMA instruction in the portable build it is a slow library call.
    const double t = (x * kInvWidth - p) * 2 - 1;
    const double t2 = t * t, t4 = t2 * t2, t8 = t4 * t4;
    const Piece& pc = tab.piece[p];
    const V2 lo = Estrin(pc.lo, t, t2, t4, t8);
    const V2 hi = Estrin(pc.hi, t, t2, t4, t8);
    const double f = p == 0 ? x * lo[0] : lo[0];
    return {f, lo[1], hi[0], hi[1], true};
  }
  if (x >= kExactPlateauX) return {kFullSlipF, 0, 0, 0, true};
  constexpr double kC = 4 * std::numbers::pi / 3;
  const double L0 = kC * x + 1.0;
  const double kp0 = 4 * std::exp(-L0);
  const double kp = kp0 * (1 - L0 * kp0 * kp0 / 4);
  const double kp3 = kp * kp * kp;
  const double q = kp * kp;
  // E(k) = 1 + q/2 (ln(4/kp) - 1/2) + O(q^2 ln kp), with ln(4/kp) = L0 to O(q L0) (and no
  // overflow of 4/kp when kp underflows: q = 0 then).
  const double E = 1 + q / 2 * (L0 - 0.5);
  return {kFullSlipF, 16 * kp3 / 3, -64 * std::numbers::pi * kp3 / (3 * E), kp, true};
}

}  // namespace twistfit::model::internal

namespace twistfit::model::internal {

MasterPoint FastMaster(double x) { return FastMasterInline(x); }

void FastMasterSpan(const double* x, MasterPoint* out, std::size_t n) {
  constexpr MasterPoint kAtInfinity{kFullSlipF, 0, 0, 0, true};
  for (std::size_t i = 0; i < n; ++i) out[i] = WithSymmetry(x[i], kAtInfinity, FastMasterInline);
}

}  // namespace twistfit::model::internal
