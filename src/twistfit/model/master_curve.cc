#include "twistfit/model/master_curve.h"

#include <cmath>
#include <limits>

#include "master_internal.h"

namespace twistfit::model {
namespace {

MasterPoint EvaluateNonNegative(Evaluator e, double x) {
  switch (e) {
    case Evaluator::kExact: return internal::ExactMaster(x);
    case Evaluator::kFast: return internal::FastMaster(x);
    case Evaluator::kLubkin: return internal::LubkinMaster(x);
    case Evaluator::kSeries: return internal::SeriesMaster(x);
  }
  return {};
}

}  // namespace

std::string_view EvaluatorName(Evaluator e) { return NameOf<Evaluator>(kEvaluators, e); }

MasterPoint EvaluateMaster(Evaluator e, double x) {
  // The series saturates at 2/3 (and is outside its validity there); the others reach 3 pi/16.
  const MasterPoint at_inf = e == Evaluator::kSeries ? MasterPoint{2.0 / 3, 0, 0, 0, false}
                                                     : MasterPoint{kFullSlipF, 0, 0, 0, true};
  return internal::WithSymmetry(x, at_inf, [e](double ax) { return EvaluateNonNegative(e, ax); });
}

void EvaluateMaster(Evaluator e, std::span<const double> x, std::span<MasterPoint> out) {
  if (e == Evaluator::kFast) return internal::FastMasterSpan(x.data(), out.data(), x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = EvaluateMaster(e, x[i]);
}

void EvaluateMasterColumns(Evaluator e, std::span<const double> x, double* f, double* dfdx, double* d2fdx2,
                           SimdCopy copy) {
  if (e == Evaluator::kFast) return internal::FastMasterColumns(x.data(), f, dfdx, d2fdx2, x.size(), copy);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const MasterPoint p = EvaluateMaster(e, x[i]);
    f[i] = p.f, dfdx[i] = p.dfdx;
    if (d2fdx2) d2fdx2[i] = p.d2fdx2;
  }
}

}  // namespace twistfit::model
