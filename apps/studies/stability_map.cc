// twistfit_stability_map — where the torsion fit can be trusted unattended (issue 8). Not a unit
// test: it fits every cell of stability_cells.h (scene x factor) over seeded replicates and prints
// a markdown report (scripts/stability_map.sh writes it to data/figures/stability_map.md and
// plots data/figures/stability_map.png from the --csv table).
//
// Per cell: fits, fraction `ok`, the statuses, the fraction `ok` with no warning, the median
// relative error of mu, G, eta (estimate/truth - 1, over every fit that gave a value), the
// coverage of the reported intervals (over the `ok` fits; a fit without an interval for the
// parameter is counted apart), the fraction of the points used, and the count of SILENT WRONG
// ANSWERS: status `ok`, no warning, and
//   - an interval of mu, G or eta that misses the truth by more than two half-widths
//     (truth < lo - (hi - lo) or truth > hi + (hi - lo)), or
//   - fewer than 80 % of the test's points used, or
//   - (wrong physics: no truth exists) nothing at all.
// Reproducible: replicate r of a cell is seeded from (--seed, FNV-1a of the cell's name, r)
// only, every fit is a pure function of its data and options, and the records are stored by
// index: the report does not depend on --threads (timings go to stderr only).
//
// Usage: twistfit_stability_map [--replicates N] [--clean-replicates N] [--seed S]
//                               [--threads T] [--csv FILE] [--only SUBSTRING] [--detail] [--no-progress]
// --only keeps the cells whose "group name" contains SUBSTRING; --detail lists every fit on stderr.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "fit_verdict.h"  // tests/analysis
#include "stability_cells.h"
#include "study_pool.h"
#include "twistfit/common/atomic_file.h"
#include "twistfit/common/heap.h"

namespace {

using twistfit::analysis::FitTorsion;
using twistfit::analysis::TorsionFitOptions;
using twistfit::analysis::TorsionFitResult;
namespace st = twistfit::studies;
namespace ts = twistfit::testing;

constexpr int kNumQ = ts::Verdict::kNumQ;
const char* const* kQName = ts::Verdict::kName;
const double kQTruth[kNumQ] = {ts::kTruth.mu, ts::kTruth.G, ts::kTruth.eta};

struct Config {
  int replicates = 24, clean_replicates = 300;
  std::uint64_t seed = 20261215;
  int threads = 0;
  std::string csv, only;
  bool progress = true;
  bool detail = false;  // every fit on stderr (status, estimates, warnings)
};

struct Record {
  ts::Verdict v;                      // status "error" when FitTorsion threw
  std::vector<std::string> warnings;  // kept for --detail (the exception's text for "error")
  std::string branches;               // the fitted branches' kinds, "+"-joined
  bool silent = false, ok_wrong = false;
  unsigned seed = 0;
};

std::uint32_t Fnv1a(const std::string& s) {
  std::uint32_t h = 2166136261u;
  for (unsigned char c : s) h = (h ^ c) * 16777619u;
  return h;
}

unsigned ReplicateSeed(const Config& c, const st::Cell& cell, int r) {
  std::seed_seq seq{static_cast<std::uint32_t>(c.seed), static_cast<std::uint32_t>(c.seed >> 32),
                    Fnv1a(cell.group + "/" + cell.name), static_cast<std::uint32_t>(r)};
  std::uint32_t out[1];
  seq.generate(out, out + 1);
  return out[0];
}

Record FitOne(const st::Cell& cell, unsigned seed) {
  Record rec;
  rec.seed = seed;
  const auto tests = cell.make(seed);
  TorsionFitOptions o;
  o.a.fixed = ts::kTruth.a;  // --a 5mm
  cell.adjust(o);
  TorsionFitResult r;
  try {
    r = FitTorsion(tests, o);
  } catch (const std::exception& e) {
    rec.v.status = "error";
    rec.warnings = {e.what()};
    return rec;
  }
  rec.v = ts::Judge(r, tests, ts::kTruth);
  rec.warnings = r.warnings;
  for (const auto& b : r.branches) rec.branches += (rec.branches.empty() ? "" : "+") + std::string(twistfit::analysis::ToString(b.kind));
  const bool wrong_physics = cell.kind == st::CellKind::kWrongPhysics;
  rec.silent = rec.v.silent_wrong(wrong_physics);
  rec.ok_wrong = rec.v.ok_but_wrong(wrong_physics);
  return rec;
}

using twistfit::studies::Median;

// What the report and the plot show of one cell.
struct Summary {
  int n = 0, ok = 0, quiet_ok = 0, silent = 0, ok_wrong = 0;
  std::string statuses;
  double err[kNumQ], cov[kNumQ];  // median relative error; coverage over ok fits with an interval
  int with_ci[kNumQ];             // ok fits with an interval
  double used = 1;                // median fraction of points used
  const Record* example = nullptr;  // the first silent wrong answer
};

Summary Summarise(const std::vector<Record>& recs) {
  Summary s;
  s.n = static_cast<int>(recs.size());
  std::map<std::string, int> by_status;
  std::vector<double> used;
  for (const auto& r : recs) {
    ++by_status[r.v.status];
    s.ok += r.v.status == "ok";
    s.quiet_ok += r.v.quiet_ok();
    s.silent += r.silent;
    s.ok_wrong += r.ok_wrong;
    if (r.silent && !s.example) s.example = &r;
    used.push_back(r.v.used);
  }
  for (const auto& [k, v] : by_status) s.statuses += (s.statuses.empty() ? "" : ", ") + k + " " + std::to_string(v);
  s.used = Median(used);
  for (int q = 0; q < kNumQ; ++q) {
    std::vector<double> e;
    int cov = 0, with = 0;
    for (const auto& r : recs) {
      e.push_back(r.v.est[q] / kQTruth[q] - 1);
      if (r.v.status != "ok" || r.v.cover[q] == ts::Verdict::kNoInterval) continue;
      ++with;
      cov += r.v.cover[q] == ts::Verdict::kCovered;
    }
    s.err[q] = Median(e);
    s.with_ci[q] = with;
    s.cov[q] = with > 0 ? static_cast<double>(cov) / with : NAN;
  }
  return s;
}

std::string Fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string Md(std::string s) {  // a table cell: no pipes, no newlines
  for (char& ch : s)
    if (ch == '|' || ch == '\n') ch = ch == '|' ? '/' : ' ';
  return s.size() > 160 ? s.substr(0, 157) + "..." : s;
}

void PrintTable(const std::vector<st::Cell>& cells, const std::vector<Summary>& sums) {
  std::printf(
      "| group | cell | fits | ok | ok, no warning | statuses | err mu | err G | err eta | cover mu | cover G | "
      "cover eta | points used | ok but wrong | silent wrong |\n|---|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Summary& s = sums[i];
    std::printf("| %s | %s | %d | %.0f %% | %.0f %% | %s |", cells[i].group.c_str(), cells[i].name.c_str(), s.n,
                100.0 * s.ok / s.n, 100.0 * s.quiet_ok / s.n, s.statuses.c_str());
    for (int q = 0; q < kNumQ; ++q) std::printf(" %s |", Fmt("%+.2g %%", 100 * s.err[q]).c_str());
    for (int q = 0; q < kNumQ; ++q)
      std::printf(" %s |", s.with_ci[q] ? (Fmt("%.0f %%", 100 * s.cov[q]) + " (" + std::to_string(s.with_ci[q]) + ")").c_str() : "–");
    std::printf(" %.0f %% | %d | %s |\n", 100 * s.used, s.ok_wrong, s.silent ? ("**" + std::to_string(s.silent) + "**").c_str() : "0");
  }
}

// Per group: cells, fits, ok, silent wrong answers (the README's summary).
void PrintGroups(const std::vector<st::Cell>& cells, const std::vector<Summary>& sums) {
  std::printf("\n### By group\n\n| group | cells | fits | ok | ok but wrong | silent wrong | cells with silent wrong |\n"
              "|---|---:|---:|---:|---:|---:|---:|\n");
  for (std::size_t i = 0; i < cells.size();) {
    std::size_t j = i;
    int n = 0, ok = 0, okw = 0, silent = 0, bad_cells = 0;
    for (; j < cells.size() && cells[j].group == cells[i].group; ++j) {
      n += sums[j].n, ok += sums[j].ok, okw += sums[j].ok_wrong, silent += sums[j].silent;
      bad_cells += sums[j].silent > 0;
    }
    std::printf("| %s | %zu | %d | %.0f %% | %d | %s | %d |\n", cells[i].group.c_str(), j - i, n, 100.0 * ok / n, okw,
                silent ? ("**" + std::to_string(silent) + "**").c_str() : "0", bad_cells);
    i = j;
  }
}

void PrintChecks(const std::vector<st::Cell>& cells, const std::vector<Summary>& sums) {
  std::printf("\n### Done-when checks (issue 8)\n\n| check | cells failing | result |\n|---|---|---|\n");
  std::string silent_cells, quiet_fail, cover_fail;
  int silent = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Summary& s = sums[i];
    silent += s.silent;
    if (s.silent) silent_cells += (silent_cells.empty() ? "" : "; ") + cells[i].name + " (" + std::to_string(s.silent) + ")";
    if (cells[i].kind != st::CellKind::kClean) continue;
    if (s.quiet_ok < 0.9 * s.n) quiet_fail += (quiet_fail.empty() ? "" : "; ") + cells[i].name + Fmt(" %.0f %%", 100.0 * s.quiet_ok / s.n);
    if (cells[i].name.find("AR(1)") != std::string::npos) continue;  // i.i.d. coverage only
    for (int q = 0; q < kNumQ; ++q)
      if (!(s.cov[q] >= 0.93 && s.cov[q] <= 0.97))
        cover_fail += (cover_fail.empty() ? "" : "; ") + cells[i].name + " " + kQName[q] + Fmt(" %.1f %%", 100 * s.cov[q]);
  }
  auto row = [](const char* what, const std::string& failing) {
    std::printf("| %s | %s | %s |\n", what, failing.empty() ? "none" : Md(failing).c_str(), failing.empty() ? "pass" : "**FAIL**");
  };
  row(("no silent wrong answer in any cell (" + std::to_string(silent) + " in all)").c_str(), silent_cells);
  row("clean tests ok without warnings in >= 90 % of fits", quiet_fail);
  row("clean i.i.d. tests: coverage of mu, G, eta in [93, 97] %", cover_fail);
}

void PrintExamples(const std::vector<st::Cell>& cells, const std::vector<Summary>& sums) {
  std::printf("\n### One silent wrong answer per cell (to rebuild: the cell's scene with Scene::seed = seed)\n\n");
  std::printf("| cell | seed | mu [lo, hi] | G [lo, hi] | eta [lo, hi] | points used |\n|---|---:|---|---|---|---:|\n");
  int n = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Record* r = sums[i].example;
    if (!r) continue;
    ++n;
    std::printf("| %s | %u |", cells[i].name.c_str(), r->seed);
    for (int q = 0; q < kNumQ; ++q)
      std::printf(" %s [%s, %s]%s |", Fmt("%.4g", r->v.est[q]).c_str(), Fmt("%.4g", r->v.lo[q]).c_str(), Fmt("%.4g", r->v.hi[q]).c_str(),
                  r->v.far_miss[q] ? " **far**" : "");
    std::printf(" %.0f %% |\n", 100 * r->v.used);
  }
  if (n == 0) std::printf("None.\n");
}

void WriteCsv(const std::string& path, const std::vector<st::Cell>& cells, const std::vector<Summary>& sums) {
  std::string text = "group,cell,kind,fits,ok,quiet_ok,silent,ok_wrong,err_mu,err_G,err_eta,cov_mu,cov_G,cov_eta,used\n";
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Summary& s = sums[i];
    const char* kind = cells[i].kind == st::CellKind::kClean ? "clean" : cells[i].kind == st::CellKind::kTruth ? "truth" : "wrong_physics";
    text += "\"" + cells[i].group + "\",\"" + cells[i].name + "\"," + kind + "," + std::to_string(s.n) + "," +
            Fmt("%.6g", static_cast<double>(s.ok) / s.n) + "," + Fmt("%.6g", static_cast<double>(s.quiet_ok) / s.n) + "," +
            std::to_string(s.silent) + "," + std::to_string(s.ok_wrong);
    for (int q = 0; q < kNumQ; ++q) text += "," + (std::isfinite(s.err[q]) ? Fmt("%.6g", s.err[q]) : "nan");
    for (int q = 0; q < kNumQ; ++q) text += "," + (std::isfinite(s.cov[q]) ? Fmt("%.6g", s.cov[q]) : "nan");
    text += "," + Fmt("%.6g", s.used) + "\n";
  }
  twistfit::WriteFileAtomically(path, text);
}

bool ParseArgs(int argc, char** argv, Config* c) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-progress" || a == "--detail") {
      (a == "--detail" ? c->detail : c->progress) = a == "--detail";
      continue;
    }
    if (i + 1 >= argc) return false;
    const char* v = argv[++i];
    char* end = nullptr;
    if (a == "--replicates") c->replicates = static_cast<int>(std::strtol(v, &end, 10));
    else if (a == "--clean-replicates") c->clean_replicates = static_cast<int>(std::strtol(v, &end, 10));
    else if (a == "--seed") c->seed = std::strtoull(v, &end, 10);
    else if (a == "--threads") c->threads = static_cast<int>(std::strtol(v, &end, 10));
    else if (a == "--csv") c->csv = v, end = const_cast<char*>(v) + std::string(v).size();
    else if (a == "--only") c->only = v, end = const_cast<char*>(v) + std::string(v).size();
    else return false;
    if (end == v || *end != '\0') return false;
  }
  return c->replicates >= 1 && c->clean_replicates >= 1 && c->threads >= 0;
}

}  // namespace

int main(int argc, char** argv) {
  twistfit::KeepFreedMemory();  // many fits in a row (twistfit/common/heap.h)
  twistfit::fit::QuietSolverLog();
  Config c;
  if (!ParseArgs(argc, argv, &c)) {
    std::fprintf(stderr,
                 "usage: twistfit_stability_map [--replicates N] [--clean-replicates N] [--seed S] [--threads T]\n"
                 "                              [--csv FILE] [--only SUBSTRING] [--detail] [--no-progress]\n");
    return 2;
  }
  std::vector<st::Cell> cells;
  for (auto& cell : st::AllCells())
    if (c.only.empty() || (cell.group + " " + cell.name).find(c.only) != std::string::npos) cells.push_back(std::move(cell));
  // Work items (cell, replicate), results stored by index.
  std::vector<std::vector<Record>> recs(cells.size());
  std::vector<std::pair<std::size_t, int>> items;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const int n = cells[i].kind == st::CellKind::kClean ? c.clean_replicates : c.replicates;
    recs[i].resize(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r) items.emplace_back(i, r);
  }
  const int N = static_cast<int>(items.size());
  twistfit::studies::RunPool(
      N, c.threads, c.progress, "stability map", "fits",
      [&](int j) {
        const auto [i, r] = items[static_cast<std::size_t>(j)];
        recs[i][static_cast<std::size_t>(r)] = FitOne(cells[i], ReplicateSeed(c, cells[i], r));
      });
  if (c.detail)
    for (std::size_t i = 0; i < cells.size(); ++i)
      for (const auto& r : recs[i]) {
        std::fprintf(stderr, "%s | seed %u | %s | mu %.5g G %.5g eta %.5g | %s, used %.0f %%%s\n", cells[i].name.c_str(),
                     r.seed, r.v.status.c_str(), r.v.est[0], r.v.est[1], r.v.est[2], r.branches.c_str(), 100 * r.v.used,
                     r.silent ? " | SILENT" : "");
        for (const auto& w : r.warnings) std::fprintf(stderr, "    warning: %s\n", w.c_str());
      }
  std::vector<Summary> sums;
  for (const auto& r : recs) sums.push_back(Summarise(r));
  std::printf("## Stability map of the torsion fit\n\n");
  std::printf(
      "`twistfit_stability_map --replicates %d --clean-replicates %d --seed %llu` (scripts/stability_map.sh): %d fits "
      "of %zu cells. Each fit is `twistfit fit --a 5mm` with the defaults (apps/studies/stability_cells.h), data from "
      "tests/analysis/synthetic.h: truth mu 0.27, G 3.42 MPa, eta 6658 Pa s, a 5 mm, P 20.05 N; unless the cell says "
      "otherwise a ramp at 0.2 rad/s to beta 0.3 rad (x 4.75), 300 points, i.i.d. noise 1.5 %% of the plateau.\n\n",
      c.replicates, c.clean_replicates, static_cast<unsigned long long>(c.seed), N, cells.size());
  std::printf(
      "err: median of estimate/truth - 1 over every fit with a value. cover: fraction of the `ok` fits whose interval "
      "holds the truth (in brackets: how many `ok` fits had an interval). points used: median fraction fitted. "
      "**silent wrong**: `ok`, no warning, and an interval of mu, G or eta missing the truth by more than two "
      "half-widths, or under 80 %% of the points used; for wrong physics every quiet `ok`. ok but wrong: `ok` (with or "
      "without a warning) and such an interval (wrong physics: every `ok`) — a warning does not make a wrong answer right.\n\n");
  PrintTable(cells, sums);
  PrintGroups(cells, sums);
  PrintChecks(cells, sums);
  PrintExamples(cells, sums);
  if (!c.csv.empty()) WriteCsv(c.csv, cells, sums);
  return 0;
}
