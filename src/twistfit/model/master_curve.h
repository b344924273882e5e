// twistfit/model/master_curve.h — the elastic torsion master curve of two Hertzian spheres
// with partial slip (Lubkin 1951, Deresiewicz 1954), dimensionless.
//
//   x  = G a^2 beta / (mu P)                    dimensionless twist
//   f  = M_e / (mu P a)                          dimensionless elastic moment
//   kp = c/a                                     stick ratio, k = sqrt(1 - kp^2)
//
// parametric in kp (../shared/docs/model.md, seed Eqs. 10 and 12):
//   x(kp) = 3/(4 pi) (K(k) - E(k))
//   f(kp) = (4/pi) int_kp^1 t^2 E(sqrt(1 - t^2)) dt
//   f'(x) = (16/3) kp^3                          (so the stiffness is S_e = (16/3) G c^3)
//   f''(x) = -(64 pi/3) kp^3 / E(k)             (d kp/dx = -4 pi kp / (3 E(k)))
// Limits: f(0) = 0, f'(0) = 16/3; f -> 3 pi/16 (seed Eq. 13) as x -> inf, with
// 3 pi/16 - f ~ 4 kp^3/(3 pi), kp ~ 4 exp(-1 - 4 pi x/3).
//
// Domain: every double x, including subnormals, +-inf. The curve is odd in x: f(-x) = -f(x);
// f' and kp are even, f'' is odd. NaN in gives NaN out (valid = false).
//
// Evaluators (selectable by name, one spelling shared by parser and printer):
//   exact  — series about full stick (in m = k^2) and full slip (in kp^2 with log terms, DLMF
//            19.12.1-2) integrated term by term, Newton for kp, evaluated in extended precision
//            (long double) and rounded once. Measured against the mpmath table
//            (data/reference): <= 0.5 ulp in f, <= 0.4 ulp x (1 + cond) in f'; ~0.6 us.
//   fast   — 52 piecewise degree-11 interpolants in x built from `exact` at first use (0.5 ms,
//            thread-safe); <= 1.7 ulp in f, <= 1.4 ulp x (1 + cond) in f'; ~13 ns. For fitting.
//   lubkin — the seed's Eq. 10 + Eq. 12 literally: GSL K(k), E(k) from the modulus, Newton on
//            them, GSL QAG quadrature for the two arcsin integrals. Kept to show where it fails
//            (cancellation near full stick, no convergence beyond x = 1.209): not for use.
//   series — the corrected two-term Deresiewicz relations (Eqs. 14-18):
//            s = 2 - sqrt(1 + 8x), f = 2/3 (1 - s^2), f' = (16/3) s/(2 - s), kp^2 = (4s - 1)/3.
//            Valid (kp real) only for x <= 33/128; saturates at f = 2/3 (13 % above 3 pi/16)
//            for x >= 3/8. `valid` is false outside x <= kSeriesValidMaxX.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

#include "twistfit/common/names.h"

namespace twistfit::model {

enum class Evaluator { kExact, kFast, kLubkin, kSeries };

// The registry of evaluators: every one with its name, in the order messages list them. Parser,
// printer and messages all use it (common/names.h: JoinNames(kEvaluators, ", ", " or ")).
inline constexpr Named<Evaluator> kEvaluators[] = {
    {Evaluator::kExact, "exact"}, {Evaluator::kFast, "fast"},
    {Evaluator::kLubkin, "lubkin"}, {Evaluator::kSeries, "series"}};

// "exact", "fast", "lubkin", "series": NameOf(kEvaluators, e). Parse with ValueOf / ParseName.
std::string_view EvaluatorName(Evaluator e);
// The default: the most accurate of the fast ones.
inline constexpr Evaluator kDefaultEvaluator = Evaluator::kFast;

// Largest x at which the two-term series still has a real stick radius (s = 1/4).
inline constexpr double kSeriesValidMaxX = 33.0 / 128.0;
// Plateau f(inf) = 3 pi/16.
inline constexpr double kFullSlipF = 0.58904862254808623221;

struct MasterPoint {
  double f = 0;      // M_e / (mu P a)
  double dfdx = 0;   // f'(x) = (16/3) kp^3 for the exact curve
  double d2fdx2 = 0; // f''(x) (needed by the Jacobian of the viscous moment)
  double kp = 1;     // stick ratio c/a in [0, 1]
  bool valid = true; // false where the evaluator is outside its domain of validity
};

MasterPoint EvaluateMaster(Evaluator e, double x);
// Batch form: out[i] = EvaluateMaster(e, x[i]); out.size() must equal x.size().
void EvaluateMaster(Evaluator e, std::span<const double> x, std::span<MasterPoint> out);
// The compiled copies of a vectorised loop (run-time dispatch): kBest runs the widest the CPU
// has; tests ask for each of the others, which must give the same bits. Asked for a copy the CPU
// lacks (CpuHasCopy false), a loop runs the widest it has below it (ResolveCopy).
enum class SimdCopy { kBest, kPortable, kAvx2, kAvx512 };
bool CpuHasCopy(SimdCopy c);      // kBest and kPortable: always; kAvx2: avx2; kAvx512: avx512f
SimdCopy ResolveCopy(SimdCopy c);  // the copy that runs when c is asked for (never kBest)

// The batch form a fit's point loop reads: f[i] = out[i].f, dfdx[i] = out[i].dfdx and, when
// d2fdx2 is not null, d2fdx2[i] = out[i].d2fdx2 of the batch form above, bit for bit, as plain
// arrays of x.size() values each; kp and valid are not formed. (Residuals need f and f' only:
// `fast` then evaluates half the lanes of its table and skips f'' beyond x = 3.25.) `fast` takes
// consecutive points that lie in one piece of its table 4 (AVX2) or 8 (AVX-512) at a time, one
// point a lane. copy (tests): which compiled copy of `fast`'s loop runs; all give the same bits.
void EvaluateMasterColumns(Evaluator e, std::span<const double> x, double* f, double* dfdx, double* d2fdx2,
                           SimdCopy copy = SimdCopy::kBest);

// The exact curve by the parameter instead of by x (for tests and tables):
// x(kp) and f(kp) for kp in [0, 1].
double ExactXOfKp(double kp);
double ExactFOfKp(double kp);

// Complete elliptic integrals from the complementary modulus kp (k = sqrt(1 - kp^2)), accurate
// for every kp in (0, 1] (K = R_F(0, kp^2, 1), E = 2 R_G(0, kp^2, 1); DLMF 19.25.1).
double EllipticKFromKp(double kp);
double EllipticEFromKp(double kp);

}  // namespace twistfit::model
