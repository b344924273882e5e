#include "twistfit/dem/material.h"

#include <cmath>

#include "twistfit/common/error.h"
#include "twistfit/common/format.h"

namespace twistfit::dem {

Estimate Estimate::Scaled(double factor) const {
  Estimate e = *this;
  e.value *= factor;
  if (e.lo) *e.lo *= factor;
  if (e.hi) *e.hi *= factor;
  if (e.sd) *e.sd *= factor;
  return e;
}

const char* PairKindName(PairKind k) { return NameOf<PairKind>(kPairKinds, k).data(); }  // literals: NUL-terminated

Material MapMaterial(const PairFit& fit, PairKind pair, double nu) {
  if (!(nu >= 0 && nu < 0.5))
    throw UsageError("--nu: Poisson's ratio must be in [0, 0.5), found " + FormatDouble(nu));
  if (!(fit.G.value > 0) || !std::isfinite(fit.G.value))
    throw UsageError("the fit's G must be positive and finite, found " + FormatDouble(fit.G.value));
  if (!(fit.mu.value > 0) || !std::isfinite(fit.mu.value))
    throw UsageError("the fit's mu must be positive and finite, found " + FormatDouble(fit.mu.value));
  // Two identical bodies in series: 1/G = 2/G_material, so G_material = 2 G; a rigid plate adds
  // nothing: G_material = G. The viscosities combine the same way (../shared/docs/model.md).
  const double body = pair == PairKind::kIdentical ? 2.0 : 1.0;
  Material m;
  m.nu = nu;
  m.G = fit.G.Scaled(body);
  m.E = m.G.Scaled(2 * (1 + nu));
  m.mu = fit.mu;
  m.has_eta = fit.has_eta;
  m.eta = fit.has_eta ? fit.eta.Scaled(body) : Estimate{};
  return m;
}

}  // namespace twistfit::dem
