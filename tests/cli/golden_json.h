// tests/cli/golden_json.h — key-by-key comparison of a command's JSON with its golden file
// (tests/golden/*.json), so that a schema or result change is a visible, named diff.
//
// Rules: objects are compared key by key in any order (a key missing from the output or extra
// in it is reported by its JSON pointer); arrays element by element (a length change is
// reported); strings, booleans and null exactly; numbers (integer or floating, either way)
// within |got - want| <= rel * max(|got|, |want|) + abs. Paths listed in `ignore` (JSON
// pointers, e.g. "/solver/message"; a segment "*" matches any one key or index, e.g.
// "/*/report/solver") are skipped with everything below them.
//
// Outputs that are not JSON become JSON documents first, so that one comparison serves all:
// CSV (RFC 4180 quoting) -> {"columns": [...], "row_count": N, "rows": [{column: cell}...]} with
// the first `head` rows (all when head < 0), a cell that parses as a finite number in full being a
// number, any other cell a string; JSON Lines -> an array of the lines' documents.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace twistfit::testing {

// Objects keep their keys in output order, so that a golden file reads like the output.
using GoldenJson = nlohmann::ordered_json;

struct GoldenTolerance {
  double rel = 0;
  double abs = 0;
  std::set<std::string> ignore;  // JSON pointers
};

// `path` matches an ignore pattern: equal, or equal segment by segment with "*" for any segment.
inline bool Ignored(const GoldenTolerance& tol, const std::string& path) {
  if (tol.ignore.count(path)) return true;
  const auto segments = [](const std::string& p) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < p.size();) {
      const std::size_t j = std::min(p.find('/', i + 1), p.size());
      out.push_back(p.substr(i + 1, j - i - 1));
      i = j;
    }
    return out;
  };
  const auto have = segments(path);
  for (const auto& pattern : tol.ignore) {
    if (pattern.find('*') == std::string::npos) continue;
    const auto want = segments(pattern);
    if (want.size() != have.size()) continue;
    bool all = true;
    for (std::size_t k = 0; k < want.size() && all; ++k) all = want[k] == "*" || want[k] == have[k];
    if (all) return true;
  }
  return false;
}

inline std::string Brief(const GoldenJson& j) {
  std::string s = j.dump();
  return s.size() > 80 ? s.substr(0, 77) + "..." : s;
}

// Appends one line per difference ("/a/b: ..."); returns the number appended.
inline int CompareJson(const GoldenJson& want, const GoldenJson& got,
                       const GoldenTolerance& tol, std::vector<std::string>* diffs,
                       const std::string& path = "") {
  if (Ignored(tol, path)) return 0;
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
      if (Ignored(tol, sub)) continue;
      if (!got.contains(it.key())) diffs->push_back(sub + ": missing (golden " + Brief(*it) + ")");
      else CompareJson(*it, got.at(it.key()), tol, diffs, sub);
    }
    for (auto it = got.begin(); it != got.end(); ++it) {
      const std::string sub = path + "/" + it.key();
      if (!want.contains(it.key()) && !Ignored(tol, sub))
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

// The cells of a CSV text, row by row ("a,\"b, c\"\n" -> {{"a", "b, c"}}).
inline std::vector<std::vector<std::string>> CsvCells(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, pending = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') cell += '"', ++i;
      else if (c == '"') quoted = false;
      else cell += c;
    } else if (c == '"') {
      quoted = pending = true;
    } else if (c == ',') {
      row.push_back(std::move(cell)), cell.clear(), pending = true;
    } else if (c == '\n') {
      row.push_back(std::move(cell)), cell.clear(), rows.push_back(std::move(row)), row.clear(), pending = false;
    } else if (c != '\r') {
      cell += c, pending = true;
    }
  }
  if (pending) row.push_back(std::move(cell)), rows.push_back(std::move(row));
  return rows;
}

inline GoldenJson CsvCellValue(const std::string& s) {
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (!s.empty() && ec == std::errc() && end == s.data() + s.size() && std::isfinite(v)) return v;
  return s;
}

inline GoldenJson CsvToJson(const std::string& text, long head = -1) {
  const auto cells = CsvCells(text);
  GoldenJson doc = {{"columns", GoldenJson::array()}, {"row_count", 0}, {"rows", GoldenJson::array()}};
  if (cells.empty()) return doc;
  const auto& header = cells[0];
  for (const auto& h : header) doc["columns"].push_back(h);
  doc["row_count"] = cells.size() - 1;
  for (std::size_t r = 1; r < cells.size() && (head < 0 || static_cast<long>(r) <= head); ++r) {
    GoldenJson row = GoldenJson::object();
    for (std::size_t k = 0; k < cells[r].size(); ++k)
      row[k < header.size() ? header[k] : "column_" + std::to_string(k + 1)] = CsvCellValue(cells[r][k]);
    doc["rows"].push_back(std::move(row));
  }
  return doc;
}

inline GoldenJson JsonLinesToJson(const std::string& text) {
  GoldenJson doc = GoldenJson::array();
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) doc.push_back(GoldenJson::parse(line));
  return doc;
}

}  // namespace twistfit::testing
