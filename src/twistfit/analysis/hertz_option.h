// twistfit/analysis/hertz_option.h — the one meaning of `--hertz` for every command that takes it
// (`fit`, `slip`, and a batch manifest's `hertz` cell, for either command).
//
// SYNTAX   R=RADIUS,(Estar=MODULUS | nu=POISSON)[,plate][,R_sd=SD][,Estar_sd=SD]
//   R        the radius of curvature of EACH FRUIT at the contact [m]: what a lab measures on the
//            fruit (about 35 mm for an apple). Both bodies are taken as spheres of radius R.
//   plate    a fruit on a flat rigid plate, instead of two fruits of radius R.
//   Hertz's relative radius, 1/R_rel = 1/R1 + 1/R2, is then
//            R_rel = R/2 (two fruits)   or   R_rel = R (a fruit on a plate),
//   and a = (3 P R_rel/(4 E*))^(1/3) (Johnson 1985, Contact Mechanics, Eqs. 4.22-4.23 with
//   1/R = 1/R1 + 1/R2 and a flat plate R2 = infinity).
//   Estar    the pair's effective Young's modulus E* [Pa], 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2
//            (a rigid plate: 1/E* = (1-nu^2)/E of the fruit), from a compression test.
//   nu       `fit` only: E* from the pair's fitted G, E* = 2 G/(1 - nu) (torsion_fit.h).
//   R_sd, Estar_sd  `slip` only: standard uncertainties, propagated into a and mu.
// Units as everywhere (35mm, 4.2MPa; a bare number is SI). Every error is a UsageError naming
// `--hertz` and the item.
#pragma once

#include <optional>
#include <string_view>

#include "twistfit/analysis/slip.h"
#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::analysis {

struct HertzOption {
  double R = 0;          // each fruit's radius [m]
  bool plate = false;    // a fruit on a flat plate
  std::optional<double> Estar, nu;
  double R_sd = 0, Estar_sd = 0;
  double RelativeRadius() const { return plate ? R : R / 2; }
};

// Parses the text; checks R > 0, exactly one of Estar (> 0) and nu (0 <= nu < 0.5), sds >= 0.
HertzOption ParseHertzOption(std::string_view text);

// For `fit`: the tie with the relative radius. UsageError when R_sd or Estar_sd is given (the fit
// does not propagate them: with Estar known to 10 %, give --a with --a-sd instead).
HertzTie FitHertzTie(const HertzOption& h);
// For `slip`: UsageError when nu is given instead of Estar (slip has no G to take E* from).
SlipHertz SlipHertzOf(const HertzOption& h);

}  // namespace twistfit::analysis
