// Internal: one function per evaluator, each for finite x >= 0 (the dispatcher in
// master_curve.cc handles sign, -0, inf and NaN).
#pragma once

#include "twistfit/model/master_curve.h"

namespace twistfit::model::internal {

MasterPoint ExactMaster(double x);
MasterPoint FastMaster(double x);
// The batch form of `fast` for any doubles (sign, inf, NaN handled as in EvaluateMaster): one
// loop in the table's translation unit, so the per-point work inlines and pipelines.
void FastMasterSpan(const double* x, MasterPoint* out, std::size_t n);
MasterPoint LubkinMaster(double x);
MasterPoint SeriesMaster(double x);

// The exact curve in extended precision for x >= 0: out = {f, f', f'', kp}. Used to build the
// `fast` tables; on x86-64 long double has a 64-bit significand (eps 5.4e-20).
void ExactMasterExtended(long double x, long double out[4]);

// Above this x the plateau is reached in double: f = 3 pi/16 rounds exactly and kp^3 < 1e-300.
inline constexpr double kExactPlateauX = 400.0;

}  // namespace twistfit::model::internal
