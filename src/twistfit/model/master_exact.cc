// The `exact` evaluator: series expansions of x(kp), f(kp) about full stick and full slip,
// summed in extended precision, with Newton for the stick ratio.
//
// Why not the seed's Eq. 12: it cancels catastrophically near full stick (../shared/docs/model.md).
// Why not K(k), E(k) from the modulus: k = sqrt(1 - kp^2) rounds to 1 near full slip.
// Why series: both x and f are integrals of complete elliptic integrals whose expansions
// about m = k^2 = 0 (DLMF 19.5.1-2) and about kp = 0 (DLMF 19.12.1-2, with logarithms) can be
// integrated term by term in closed form; at the switch m = kp^2 = 1/2 both converge like 2^-n.
// Why long double: the result is summed with 11 guard bits and rounded once, so the error in
// double is ~0.5 ulp plus the (<= 1) conditioning of f in x; the same policy Boost.Math uses
// (promote_double). Where long double is double this degrades to a few ulp.
//
// Region A (m = 1 - kp^2 <= 1/2):
//   K = pi/2 sum c_n m^n,  c_n = ((1/2)_n/n!)^2;  E = pi/2 sum c_n m^n/(1 - 2n)
//   x = 3/(4 pi)(K - E) = 3/8 sum_{n>=1} c_n 2n/(2n-1) m^n
//   f = (2/pi) int_0^m sqrt(1-s) E(s) ds = sum_{n>=0} g_n m^{n+1}/(n+1),
//       g_n = sum_j d_j e_{n-j}, sqrt(1-s) = sum d_j s^j, e_n = c_n/(1-2n)
// Region B (q = kp^2 <= 1/2), L = ln(4/kp):
//   K = sum c_n q^n (L - s_n),  s_n = sum_{j=1}^n 1/(j(2j-1))                  (DLMF 19.12.1)
//   E = 1 + 1/2 sum h_n q^{n+1} (L - r_n), h_n = (1/2)_n (3/2)_n/(n!(n+1)!),
//       r_n = s_n + 1/((2n+1)(2n+2))                                           (DLMF 19.12.2)
//   3 pi/16 - f = (4/pi) int_0^kp t^2 E'(t) dt
//       = (4/pi) [kp^3/3 + 1/2 sum h_n kp^{2n+5}/(2n+5) (L + 1/(2n+5) - r_n)]
#include <cmath>
#include <numbers>

#include "master_internal.h"

namespace twistfit::model::internal {
namespace {

using LD = long double;
constexpr int kTerms = 100;  // 2^-100 < eps of long double: more than enough at m, q <= 1/2
constexpr LD kPi = 3.141592653589793238462643383279502884L;
constexpr LD kLn4 = 1.386294361119890618834464242916353136L;
constexpr LD kTiny = 1e-22L;  // relative size of the first neglected term

struct Coeffs {
  LD xa[kTerms];  // x(m) = sum xa[n] m^n
  LD fa[kTerms];  // f(m) = sum fa[n] m^n
  LD ea[kTerms];  // E(m) = pi/2 sum ea[n] m^n
  LD c[kTerms];   // region B
  LD s[kTerms];
  LD h[kTerms];
  LD r[kTerms];
};

constexpr Coeffs MakeCoeffs() {
  Coeffs k{};
  LD d[kTerms]{};
  k.c[0] = 1;
  d[0] = 1;
  k.h[0] = 1;
  k.s[0] = 0;
  for (int n = 1; n < kTerms; ++n) {
    const LD nn = n;
    k.c[n] = k.c[n - 1] * ((2 * nn - 1) / (2 * nn)) * ((2 * nn - 1) / (2 * nn));
    d[n] = d[n - 1] * (nn - 1.5L) / nn;
    k.h[n] = k.h[n - 1] * ((nn - 0.5L) * (nn + 0.5L)) / (nn * (nn + 1));
    k.s[n] = k.s[n - 1] + 1 / (nn * (2 * nn - 1));
  }
  for (int n = 0; n < kTerms; ++n) {
    const LD nn = n;
    k.ea[n] = k.c[n] / (1 - 2 * nn);
    k.xa[n] = n == 0 ? 0 : 0.375L * k.c[n] * (2 * nn) / (2 * nn - 1);
    k.r[n] = k.s[n] + 1 / ((2 * nn + 1) * (2 * nn + 2));
  }
  k.fa[0] = 0;
  for (int n = 0; n + 1 < kTerms; ++n) {
    LD g = 0;
    for (int j = 0; j <= n; ++j) g += d[j] * k.ea[n - j];
    k.fa[n + 1] = g / (n + 1);
  }
  return k;
}

constexpr Coeffs kC = MakeCoeffs();

struct AState {  // region A at m
  LD x, dxdm, f, E;
};

AState EvalA(LD m, bool want_f) {
  AState st{0, 0, 0, 0};
  LD mn = 1;  // m^(n-1)
  LD e = kC.ea[0];
  for (int n = 1; n < kTerms; ++n) {
    const LD dx = kC.xa[n] * mn;  // coefficient * m^(n-1)
    st.dxdm += n * dx;
    st.x += dx * m;
    const LD te = kC.ea[n] * mn * m;
    e += te;
    if (want_f) st.f += kC.fa[n] * mn * m;
    mn *= m;
    if (mn < kTiny) break;  // every coefficient is <= 1 and the leading terms are O(m)
  }
  st.E = kPi / 2 * e;
  return st;
}

struct BState {  // region B at kp
  LD x, f, E;
};

BState EvalB(LD kp, bool want_f) {
  const LD q = kp * kp;
  const LD L = kLn4 - std::log(kp);
  LD K = L;  // n = 0 term
  LD Em1 = 0;  // E - 1
  LD D = 0;  // sum part of the deficit
  LD qn = 1;  // q^n
  LD kp5 = kp * kp * kp * kp * kp;  // kp^(2n+5)
  for (int n = 0; n < kTerms; ++n) {
    if (n > 0) K += kC.c[n] * qn * (L - kC.s[n]);
    const LD te = kC.h[n] * qn * q * (L - kC.r[n]);
    Em1 += te;
    if (want_f) {
      const LD p = 2 * n + 5;
      D += kC.h[n] * kp5 / p * (L + 1 / p - kC.r[n]);
      kp5 *= q;
    }
    qn *= q;
    if (qn < kTiny) break;  // terms relative to the leading ones are O(q^n)
  }
  Em1 *= 0.5L;
  BState st;
  st.E = 1 + Em1;
  st.x = 3 / (4 * kPi) * (K - st.E);
  st.f = want_f ? 3 * kPi / 16 - 4 / kPi * (kp * kp * kp / 3 + 0.5L * D) : 0;
  return st;
}

// x at the region switch m = q = 1/2.
LD SplitX() {
  static const LD xs = EvalA(0.5L, false).x;
  return xs;
}

void Solve(LD x, LD out[4]) {
  if (x == 0) {
    out[0] = 0;
    out[1] = 16.0L / 3;
    out[2] = -128.0L / 3;
    out[3] = 1;
    return;
  }
  LD kp, kp3, E, f;
  if (x <= SplitX()) {
    // Newton on m from the inverse of the corrected Eq. 16 (error O(m^3)).
    // Newton converges quadratically: once a step is below 1e-10, one more step is final.
    LD m = x < 1e-4L ? 16 * x / 3 : (std::sqrt(64 + 512 * x) - 8) / 6;
    AState st{};
    for (int it = 0, last = 0; it < 40 && !last; ++it) {
      st = EvalA(m, false);
      const LD dm = (st.x - x) / st.dxdm;
      m -= dm;
      last = std::fabs(dm) <= 1e-10L * m;
    }
    st = EvalA(m, true);
    f = st.f;
    E = st.E;
    kp = std::sqrt(1 - m);
    kp3 = (1 - m) * kp;
  } else {
    // Newton on u = ln kp, from kp ~ 4 exp(-1 - 4 pi x/3) with its first correction
    // (K - E = (1 - q/4) L - 1 + O(q^2 L)).
    const LD L0 = 1 + 4 * kPi * x / 3;
    LD u = kLn4 - L0;
    const LD q0 = std::exp(2 * u);
    u = kLn4 - L0 / (1 - q0 / 4);
    if (u > -0.3465735902799726547L) u = -0.3465735902799726547L;  // keep q <= 1/2
    BState st{};
    for (int it = 0, last = 0; it < 40 && !last; ++it) {
      st = EvalB(std::exp(u), false);
      const LD du = (st.x - x) * (4 * kPi) / (3 * st.E);  // dx/du = -3E/(4 pi)
      u += du;
      last = std::fabs(du) <= 1e-10L;
    }
    kp = std::exp(u);
    st = EvalB(kp, true);
    f = st.f;
    E = st.E;
    kp3 = kp * kp * kp;
  }
  out[0] = f;
  out[1] = 16 * kp3 / 3;
  out[2] = -64 * kPi * kp3 / (3 * E);
  out[3] = kp;
}

}  // namespace

void ExactMasterExtended(long double x, long double out[4]) {
  if (x >= kExactPlateauX) {
    out[0] = 3 * kPi / 16;
    out[1] = out[2] = out[3] = 0;
    return;
  }
  Solve(x, out);
}

MasterPoint ExactMaster(double x) {
  LD v[4];
  ExactMasterExtended(x, v);
  return MasterPoint{static_cast<double>(v[0]), static_cast<double>(v[1]),
                     static_cast<double>(v[2]), static_cast<double>(v[3]), true};
}

}  // namespace twistfit::model::internal

namespace twistfit::model {

double ExactXOfKp(double kp) {
  using namespace internal;
  if (!(kp > 0)) return kp == 0 ? INFINITY : NAN;
  if (kp >= 1) return kp == 1 ? 0.0 : NAN;
  const LD k = kp;
  if (k * k >= 0.5L) return static_cast<double>(EvalA((1 - k) * (1 + k), false).x);
  return static_cast<double>(EvalB(k, false).x);
}

double ExactFOfKp(double kp) {
  using namespace internal;
  if (!(kp >= 0) || kp > 1) return NAN;
  if (kp == 0) return kFullSlipF;
  const LD k = kp;
  if (k * k >= 0.5L) return static_cast<double>(EvalA((1 - k) * (1 + k), true).f);
  return static_cast<double>(EvalB(k, true).f);
}

double EllipticKFromKp(double kp) {
  using namespace internal;
  if (!(kp > 0) || kp > 1) return kp == 0 ? INFINITY : NAN;
  const LD k = kp;
  if (k * k >= 0.5L) {
    const LD m = (1 - k) * (1 + k);
    LD s = 0, mn = 1;
    for (int n = 0; n < kTerms; ++n, mn *= m) s += kC.c[n] * mn;
    return static_cast<double>(kPi / 2 * s);
  }
  const LD q = k * k, L = kLn4 - std::log(k);
  LD K = 0, qn = 1;
  for (int n = 0; n < kTerms; ++n, qn *= q) K += kC.c[n] * qn * (L - kC.s[n]);
  return static_cast<double>(K);
}

double EllipticEFromKp(double kp) {
  using namespace internal;
  if (!(kp >= 0) || kp > 1) return NAN;
  if (kp == 0) return 1.0;
  const LD k = kp;
  if (k * k >= 0.5L) return static_cast<double>(EvalA((1 - k) * (1 + k), false).E);
  return static_cast<double>(EvalB(k, false).E);
}

}  // namespace twistfit::model
