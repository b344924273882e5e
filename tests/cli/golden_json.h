// tests/cli/golden_json.h — key-by-key comparison of a command's JSON with its golden file
// (tests/golden/*.json), so that a schema or result change is a visible, named diff.
//
// Rules: objects are compared key by key in any order (a key missing from the output or extra
// in it is reported by its JSON pointer); arrays element by element (a length change is
// reported); strings, booleans and null exactly; numbers (integer or floating, either way)
// within |got - want| <= rel * max(|got|, |want|) + abs. Paths listed in `ignore` (JSON
// pointers, e.g. "/solver/message") are skipped with everything below them.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace twistfit::testing {

struct GoldenTolerance {
  double rel = 0;
  double abs = 0;
  std::set<std::string> ignore;  // JSON pointers
};

inline std::string Brief(const nlohmann::json& j) {
  std::string s = j.dump();
  return s.size() > 80 ? s.substr(0, 77) + "..." : s;
}

// Appends one line per difference ("/a/b: ..."); returns the number appended.
inline int CompareJson(const nlohmann::json& want, const nlohmann::json& got,
                       const GoldenTolerance& tol, std::vector<std::string>* diffs,
                       const std::string& path = "") {
  if (tol.ignore.count(path)) return 0;
  const std::size_t before = diffs->size();
  const std::string where = path.empty() ? "/" : path;
  if (want.is_number() && got.is_number()) {
    const double w = want.get<double>(), g = got.get<double>();
    const double allowed = tol.rel * std::max(std::abs(w), std::abs(g)) + tol.abs;
    if (!(std::abs(g - w) <= allowed) && !(w == g)) {
      std::ostringstream os;
      os.precision(17);
      os << where << ": number " << g << ", golden " << w << " (relative difference "
         << std::abs(g - w) / std::max(std::abs(w), 1e-300) << ", allowed rel " << tol.rel
         << " abs " << tol.abs << ")";
      diffs->push_back(os.str());
    }
  } else if (want.type() != got.type()) {
    diffs->push_back(where + ": " + got.type_name() + " " + Brief(got) + ", golden " +
                     want.type_name() + " " + Brief(want));
  } else if (want.is_object()) {
    for (auto it = want.begin(); it != want.end(); ++it) {
      const std::string sub = path + "/" + it.key();
      if (tol.ignore.count(sub)) continue;
      if (!got.contains(it.key())) diffs->push_back(sub + ": missing (golden " + Brief(*it) + ")");
      else CompareJson(*it, got.at(it.key()), tol, diffs, sub);
    }
    for (auto it = got.begin(); it != got.end(); ++it) {
      const std::string sub = path + "/" + it.key();
      if (!want.contains(it.key()) && !tol.ignore.count(sub))
        diffs->push_back(sub + ": extra key (" + Brief(*it) + ")");
    }
  } else if (want.is_array()) {
    if (want.size() != got.size())
      diffs->push_back(where + ": " + std::to_string(got.size()) + " elements, golden " +
                       std::to_string(want.size()));
    for (std::size_t i = 0; i < std::min(want.size(), got.size()); ++i)
      CompareJson(want[i], got[i], tol, diffs, path + "/" + std::to_string(i));
  } else if (want != got) {
    diffs->push_back(where + ": " + Brief(got) + ", golden " + Brief(want));
  }
  return static_cast<int>(diffs->size() - before);
}

}  // namespace twistfit::testing
