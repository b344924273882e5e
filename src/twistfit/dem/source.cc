#include "twistfit/dem/source.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "twistfit/common/error.h"
#include "twistfit/common/format.h"

namespace twistfit::dem {
namespace {

using nlohmann::json;

std::string ReadWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "cannot open the file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Byte offset -> 1-based line and column, for parse errors.
Location LocationAt(const std::string& path, const std::string& text, std::size_t byte) {
  Location loc{path, 1, 1};
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') ++loc.line, loc.col = 1;
    else ++loc.col;
  }
  return loc;
}

double NumberAt(const json& j, const std::string& path, const std::string& what) {
  if (!j.is_number()) throw InputError({path, 0, 0}, "expected a number at " + what);
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError({path, 0, 0}, "expected a finite number at " + what);
  return v;
}

Estimate EstimateFromFit(const json& params, const char* name, const std::string& path, double* level) {
  if (!params.contains(name) || !params[name].is_object())
    throw InputError({path, 0, 0}, std::string("expected parameters.") + name + " in a twistfit.fit/1 JSON");
  const json& p = params[name];
  Estimate e;
  e.value = NumberAt(p.value("value", json()), path, std::string("parameters.") + name + ".value");
  for (auto it = p.begin(); it != p.end(); ++it) {
    if (it.key().rfind("ci", 0) != 0 || it.key() == "ci_method" || !it->is_array() || it->size() != 2) continue;
    e.lo = NumberAt((*it)[0], path, std::string("parameters.") + name + "." + it.key() + "[0]");
    e.hi = NumberAt((*it)[1], path, std::string("parameters.") + name + "." + it.key() + "[1]");
    const std::string digits = it.key().substr(2);  // "95", "90", "99.9"
    char* end = nullptr;
    const double pct = std::strtod(digits.c_str(), &end);
    if (!digits.empty() && end == digits.c_str() + digits.size() && pct > 0 && pct < 100) *level = pct / 100;
  }
  return e;
}

// One CSV record (RFC 4180 quotes); `line` is 1-based for errors.
std::vector<std::string> SplitCsv(const std::string& rec, const std::string& path, std::uint64_t line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < rec.size(); ++i) {
    const char ch = rec[i];
    if (quoted) {
      if (ch == '"' && i + 1 < rec.size() && rec[i + 1] == '"') out.back() += '"', ++i;
      else if (ch == '"') quoted = false;
      else out.back() += ch;
    } else if (ch == '"') quoted = true;
    else if (ch == ',') out.emplace_back();
    else if (ch != '\r') out.back() += ch;
  }
  if (quoted) throw InputError({path, line, out.size()}, "expected a closing quote before the end of the line");
  return out;
}

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::uint64_t> lines;
  int Column(const std::string& name, const std::string& path) const {
    const int i = ColumnIf(name);
    if (i < 0) throw InputError({path, 1, 0}, "expected a column \"" + name + "\" in the header");
    return i;
  }
  int ColumnIf(const std::string& name) const {  // -1 when absent
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

CsvTable ReadCsv(const std::string& path) {
  std::istringstream in(ReadWhole(path));
  CsvTable t;
  std::string rec;
  std::uint64_t line = 0;
  while (std::getline(in, rec)) {
    ++line;
    if (rec.empty() || rec == "\r") continue;
    auto fields = SplitCsv(rec, path, line);
    if (t.header.empty()) { t.header = std::move(fields); continue; }
    if (fields.size() != t.header.size())
      throw InputError({path, line, 0}, "expected " + std::to_string(t.header.size()) + " fields, found " +
                                            std::to_string(fields.size()));
    t.rows.push_back(std::move(fields));
    t.lines.push_back(line);
  }
  if (t.header.empty()) throw InputError({path, 0, 0}, "expected a header line, found an empty file");
  return t;
}

double CsvNumber(const std::string& cell, const std::string& path, std::uint64_t line, int col, bool allow_empty,
                 bool* present) {
  *present = !cell.empty();
  if (cell.empty()) {
    if (allow_empty) return 0;
    throw InputError({path, line, static_cast<std::uint64_t>(col + 1)}, "expected a number, found an empty cell");
  }
  std::size_t used = 0;
  double v = 0;
  try { v = std::stod(cell, &used); } catch (const std::exception&) { used = 0; }
  if (used != cell.size() || !std::isfinite(v))
    throw InputError({path, line, static_cast<std::uint64_t>(col + 1)}, "expected a finite number, found \"" + cell + "\"");
  return v;
}

}  // namespace

PairFit ReadFitJson(const std::string& path) {
  const std::string text = ReadWhole(path);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(LocationAt(path, text, e.byte == 0 ? 0 : e.byte - 1), "expected a twistfit fit JSON: " + std::string(e.what()));
  }
  if (!j.is_object() || j.value("schema", std::string()) != "twistfit.fit/1")
    throw InputError({path, 0, 0}, "expected a JSON object with \"schema\": \"twistfit.fit/1\" (twistfit fit --json)");
  if (!j.contains("parameters") || !j["parameters"].is_object())
    throw InputError({path, 0, 0}, "expected \"parameters\" in a twistfit.fit/1 JSON");
  PairFit f;
  f.kind = "fit";
  f.source = path;
  const json& params = j["parameters"];
  f.mu = EstimateFromFit(params, "mu", path, &f.level);
  f.G = EstimateFromFit(params, "G", path, &f.level);
  const std::string model = j.contains("model") && j["model"].is_object() ? j["model"].value("name", std::string()) : "";
  if (params.contains("eta") && model != "elastic") {
    f.eta = EstimateFromFit(params, "eta", path, &f.level);
    f.has_eta = f.eta.value > 0;
  }
  if (j.contains("level") && j["level"].is_number()) f.level = j["level"].get<double>();
  f.status = j.value("status", std::string("missing"));
  if (f.status != "ok") {
    std::string reason;
    if (j.contains("warnings") && j["warnings"].is_array())
      for (const auto& w : j["warnings"])
        if (w.is_string()) reason += (reason.empty() ? "" : "; ") + w.get<std::string>();
    f.reason = reason.empty() ? "the fit gives no reason" : reason;
  }
  return f;
}

PairFit ReadBatchGroup(const std::string& dir, const std::string& group) {
  const std::string gpath = dir + "/groups.csv";
  const CsvTable g = ReadCsv(gpath);
  const int cg = g.Column("group", gpath), cq = g.Column("quantity", gpath), cn = g.Column("n", gpath);
  const int cm = g.Column("mean", gpath), cs = g.Column("sd", gpath);
  const int clo = g.Column("ci95_lo", gpath), chi = g.Column("ci95_hi", gpath), ctau = g.ColumnIf("tau");
  std::map<std::string, Estimate> q;
  std::map<std::string, int> counts;
  std::vector<std::string> groups;
  for (std::size_t r = 0; r < g.rows.size(); ++r) {
    const auto& row = g.rows[r];
    if (std::find(groups.begin(), groups.end(), row[cg]) == groups.end()) groups.push_back(row[cg]);
    if (row[cg] != group) continue;
    const std::uint64_t line = g.lines[r];
    bool present = false;
    Estimate e;
    e.value = CsvNumber(row[cm], gpath, line, cm, false, &present);
    // The spread: tau (between fruit) when the batch could estimate it, else the samples' sd.
    const double sd = CsvNumber(row[cs], gpath, line, cs, true, &present);
    if (present) e.sd = sd, e.sd_kind = "sd";
    const double tau = ctau < 0 ? 0 : CsvNumber(row[ctau], gpath, line, ctau, true, &present);
    if (ctau >= 0 && present) {
      if (tau < 0) throw InputError({gpath, line, static_cast<std::uint64_t>(ctau + 1)}, "expected tau >= 0");
      e.sd = tau, e.sd_kind = "tau";
    }
    const double lo = CsvNumber(row[clo], gpath, line, clo, true, &present);
    bool present_hi = false;
    const double hi = CsvNumber(row[chi], gpath, line, chi, true, &present_hi);
    if (present && present_hi) e.lo = lo, e.hi = hi;
    q[row[cq]] = e;
    counts[row[cq]] = static_cast<int>(CsvNumber(row[cn], gpath, line, cn, false, &present));
  }
  if (q.empty()) {
    std::string known;
    for (const auto& name : groups) known += (known.empty() ? "" : ", ") + name;
    throw UsageError("--group: no group \"" + group + "\" in " + gpath + " (groups there: " +
                     (known.empty() ? "none" : known) + ")");
  }
  for (const char* need : {"mu", "G"})
    if (!q.count(need)) throw InputError({gpath, 0, 0}, std::string("expected a row for quantity \"") + need + "\" of group \"" + group + "\"");
  PairFit f;
  f.kind = "batch_group";
  f.source = dir + " (group " + group + ")";
  f.mu = q["mu"], f.G = q["G"];
  f.samples = counts["mu"];
  if (q.count("eta") && q["eta"].value > 0) f.eta = q["eta"], f.has_eta = true;
  // The group's samples that are not ok (their numbers are not in the group's mean).
  const std::string spath = dir + "/summary.csv";
  const CsvTable s = ReadCsv(spath);
  const int ss = s.Column("sample", spath), sg = s.Column("group", spath);
  const int st = s.Column("status", spath), sm = s.Column("message", spath);
  int bad = 0;
  std::string reason;
  for (const auto& row : s.rows) {
    if (row[sg] != group || row[st] == "ok") continue;
    ++bad;
    reason += (reason.empty() ? "" : "; ") + row[ss] + ": " + row[st] + (row[sm].empty() ? "" : " (" + row[sm] + ")");
  }
  f.status = bad == 0 ? "ok" : "samples_not_ok";
  if (bad > 0) f.reason = std::to_string(bad) + " sample(s) of group \"" + group + "\" are not ok: " + reason;
  return f;
}

}  // namespace twistfit::dem
