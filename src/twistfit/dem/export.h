// twistfit/dem/export.h — one DEM export: material, the law chosen for a code, every
// candidate's error, and the writers (one per code, selectable by name).
//
// The chosen law is the simplest (twist_laws.h order) of the laws the code has that is within
// the scene's tolerance. When none is, status is "no_law_within_tolerance", the law with the
// smallest error among the code's own is written anyway (marked so in the output and the JSON),
// and the command exits 1 (../shared/docs/cli.md: the job ran but failed).
// Codes and the laws they have (LAMMPS 29 Sep 2021 pair granular; LIGGGHTS-PUBLIC 3.x;
// Yade 2023.02; EDEM built-in models):
//   lammps    none, sds, marshall   an `include`-able fragment: pair_style granular + pair_coeff
//   liggghts  none                  no twisting law of its own (rolling_friction ... torsionTorque
//                                   on only adds twist to a rolling law with rolling parameters)
//   yade      none, sds             Hertz-Mindlin has no twisting; the linear CohFrictMat law has
//                                   a twist spring + slider (sds) - the values, a Python snippet
//   edem      none                  Hertz-Mindlin (no slip) has no twisting: a parameter table,
//                                   with the sds/marshall values for a custom (API) contact model
// What the fit cannot give (normal damping as restitution, the tangential damping ratio) is left
// as a named variable the user must define, never a number.
#pragma once

#include <string>
#include <vector>

#include "twistfit/dem/material.h"
#include "twistfit/dem/twist_laws.h"

namespace twistfit::dem {

struct Export {
  std::string code;
  PairKind pair = PairKind::kIdentical;
  PairFit fit;
  Material material;
  Scene scene;
  Contact contact;
  std::vector<Candidate> candidates;  // every law, twist_laws.h order
  std::vector<bool> available;        // per candidate: does this code have it
  std::size_t chosen = 0;             // index into candidates
  std::string status;                 // "ok" | "no_law_within_tolerance"
  std::string version;                // twistfit version, for provenance
  std::vector<std::string> notes;     // what the export does not cover, in sentences
  const Candidate& law() const { return candidates[chosen]; }
};

struct CodeWriter {
  const char* name;
  const char* description;
  std::vector<LawKind> laws;
  std::string (*write)(const Export&);
};

const std::vector<CodeWriter>& Codes();
const CodeWriter* FindCode(const std::string& name);
std::string KnownCodes();  // "lammps, liggghts, yade, edem"

// Throws UsageError for an unknown code or a bad scene (P range, twist, R, tolerance).
Export MakeExport(const PairFit& fit, PairKind pair, double nu, const Scene& scene, const std::string& code,
                  const std::string& version);

// The JSON (schema twistfit.dem/1, ../shared/docs/cli.md "dem").
std::string ToJson(const Export& e);

// The error report every writer carries, each line prefixed with `comment` ("# ", "// ").
std::string ErrorReport(const Export& e, const std::string& comment);

// Writers (also reachable through Codes()).
std::string WriteLammps(const Export& e);
std::string WriteLiggghts(const Export& e);
std::string WriteYade(const Export& e);
std::string WriteEdem(const Export& e);

}  // namespace twistfit::dem
