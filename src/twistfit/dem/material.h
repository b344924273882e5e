// twistfit/dem/material.h — material parameters of one fruit from a fit of a pair.
//
// The fit's G and eta are the pair's effective values, 1/G = 1/G1 + 1/G2 (docs/model.md,
// Conventions). A DEM code wants each body's own material:
//   two identical fruits (--pair identical):  G_material = 2 G,  eta_material = 2 eta
//   fruit on a rigid plate (--pair plate):    G_material = G,    eta_material = eta
//   E = 2 G_material (1 + nu)                 (isotropic elasticity; nu given, never defaulted)
//   mu as fitted.
// Intervals and spreads are mapped through the same (monotone, linear) formulas; nu is taken
// as exact. Units SI: G, E in Pa, eta in Pa.s. Pure functions, thread-safe.
#pragma once

#include <optional>
#include <string>

namespace twistfit::dem {

// A value with what is known about its uncertainty (all optional: a fixed parameter has none).
struct Estimate {
  double value = 0;
  std::optional<double> lo, hi;  // confidence interval at `level`
  std::optional<double> sd;      // between-fruit spread (a batch group), same units
  std::string sd_kind;           // where sd came from: "tau" or "sd" (source.h, ReadBatchGroup)
  Estimate Scaled(double factor) const;  // every part times factor (> 0)
};

// What a fit (or a batch group) says about the pair: the input to the mapping.
struct PairFit {
  Estimate mu, G, eta;     // G, eta: the pair's effective values
  bool has_eta = false;    // false for an elastic fit (eta not determined)
  double level = 0.95;     // level of the intervals
  std::string status;      // the fit's own status ("ok", ...)
  std::string reason;      // why, when the status is not ok
  std::string source;      // file (and group) it came from
  std::string kind;        // "fit" or "batch_group"
  int samples = 1;         // fruits behind the numbers (a batch group: n)
};

enum class PairKind { kIdentical, kPlate };
const char* PairKindName(PairKind k);
std::optional<PairKind> PairKindFromName(const std::string& name);

struct Material {
  Estimate G;    // G_material [Pa]
  Estimate E;    // E [Pa]
  double nu = 0;
  Estimate mu;
  Estimate eta;  // eta_material [Pa.s] (meaningful only when has_eta)
  bool has_eta = false;
};

// Throws UsageError unless 0 <= nu < 0.5 and the fit's G, mu are positive and finite.
Material MapMaterial(const PairFit& fit, PairKind pair, double nu);

}  // namespace twistfit::dem
