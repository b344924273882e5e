#include "batch_report.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "twistfit/batch/summary.h"
#include "twistfit/common/format.h"

namespace twistfit::cli {
namespace {

namespace fs = std::filesystem;

// A group's file name: letters, digits, '-', '_', '.' kept, the rest '_'; "" -> "all".
std::string PlotName(const std::string& group) {
  std::string s;
  for (const char c : group) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return s.empty() || s[0] == '.' ? "all" + s : s;
}

void PrintTable(const batch::SummaryCounts& c) {
  std::printf("%-16s %5s %7s  %-28s %10s %10s\n", "group", "ok", "failed", "mu mean [95% interval]", "sd", "tau");
  for (std::size_t i = 0; i < c.groups.size(); ++i) {
    const batch::GroupStatistics& mu = c.stats[i][0];
    std::string mean = mu.mean ? FormatSignificant(*mu.mean, 4) : "-";
    if (mu.ci_lo) mean += " [" + FormatSignificant(*mu.ci_lo, 4) + ", " + FormatSignificant(*mu.ci_hi, 4) + "]";
    std::printf("%-16s %5zu %7zu  %-28s %10s %10s\n", c.groups[i].empty() ? "(none)" : c.groups[i].c_str(), mu.n,
                c.group_failed[i],
                mean.c_str(), mu.sd ? FormatSignificant(*mu.sd, 4).c_str() : "-", mu.tau ? FormatSignificant(*mu.tau, 4).c_str() : "-");
  }
}

std::string Clock(double s) {
  const long t = std::lround(std::max(0.0, s));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

}  // namespace

void RemoveStaleTemporaries(const std::string& out_dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out_dir, ec)) {
    const std::string name = e.path().filename().string();
    for (const char* f : batch::kOutputFiles)
      if (name.rfind(std::string(f) + ".tmp.", 0) == 0) fs::remove(e.path(), ec);
  }
  for (const auto& e : fs::directory_iterator(fs::path(out_dir) / "plots", ec))
    if (e.path().filename().string().find(".svg.tmp.") != std::string::npos) fs::remove(e.path(), ec);
}

namespace {

// The summaries: the streamed ones when the stream came through, else from the store.
batch::SummaryCounts Summaries(batch::Store& store, const std::string& out_dir, batch::SummaryStream* stream) {
  if (stream && stream->complete()) return stream->Finish();
  if (stream) stream->Abandon();
  return batch::WriteSummaries(store, out_dir);
}

}  // namespace

int FinishBatch(batch::Store& store, const std::string& out_dir, bool plots, double* output_s,
                batch::SummaryStream* stream) {
  const auto t0 = std::chrono::steady_clock::now();
  const batch::SummaryCounts c = Summaries(store, out_dir, stream);
  if (plots) {
    fs::create_directories(fs::path(out_dir) / "plots");
    for (const std::string& g : c.groups) {
      try {
        const std::size_t i = std::size_t(&g - c.groups.data());
        WriteGroupPlot(store, g, c.stats[i][0], (fs::path(out_dir) / "plots" / (PlotName(g) + ".svg")).string());
      } catch (const std::exception& e) {
        std::fprintf(stderr, "twistfit batch: warning: no plot for group \"%s\": %s\n", g.c_str(), e.what());
      }
    }
  }
  if (output_s) *output_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  PrintTable(c);
  std::fprintf(stderr, "twistfit batch: %zu samples: %zu ok, %zu failed%s -> %s\n", c.samples, c.ok, c.failed,
               c.not_run ? (" (" + std::to_string(c.not_run) + " not run)").c_str() : "",
               (fs::path(out_dir) / "summary.csv").c_str());
  return c.failed == 0 ? 0 : 1;
}

batch::RunOptions::ProgressFn ProgressBar(std::size_t total) {
  if (!isatty(STDERR_FILENO) || total == 0) return nullptr;
  auto last = std::make_shared<double>(-1);
  return [total, last](const batch::Progress& p) {
    if (p.done != total && p.elapsed_s - *last < 0.1) return;
    *last = p.elapsed_s;
    const double rate = p.elapsed_s > 0 ? double(p.done) / p.elapsed_s : 0;
    const int width = 30, filled = int(width * double(p.done) / double(total));
    std::string bar(std::size_t(filled), '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r[%s] %zu/%zu done, %zu failed, %.0f/s, %s left ", bar.c_str(), p.done, total, p.failed, rate,
                 rate > 0 ? Clock(double(total - p.done) / rate).c_str() : "?");
    std::fflush(stderr);
  };
}

void EndProgressBar() {
  if (isatty(STDERR_FILENO)) std::fputc('\n', stderr);
}

}  // namespace twistfit::cli
