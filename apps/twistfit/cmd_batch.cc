// twistfit batch — many samples in one process, into a results store (../shared/docs/cli.md, "batch").
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "batch_report.h"
#include "commands.h"
#include "twistfit/batch/command.h"
#include "twistfit/batch/manifest.h"
#include "twistfit/batch/runner.h"
#include "twistfit/batch/store.h"
#include "twistfit/batch/summary.h"
#include "twistfit/common/error.h"

namespace twistfit::cli {
namespace {

namespace fs = std::filesystem;

struct BatchCliOptions {
  std::string input, out, command = "fit", shard, group_by = "dir";
  int jobs = 0;
  bool no_plots = false, timing = false;
  std::map<std::string, std::string> values;                 // the command's options
  std::map<std::string, std::vector<std::string>> repeated;  // NAME=V options, repeatable
};

std::string Flag(const std::string& name) {
  std::string f = "--" + name;
  for (char& c : f) c = c == '_' ? '-' : c;
  return f;
}

batch::OptionSet Defaults(const BatchCliOptions& c) {
  batch::OptionSet o;
  for (const auto& [k, v] : c.values) o.emplace_back(k, v);
  for (const auto& [k, v] : c.repeated) {
    std::string joined;
    for (const auto& item : v) joined += (joined.empty() ? "" : ";") + item;
    o.emplace_back(k, joined);
  }
  return batch::Override({}, o);
}

std::pair<std::size_t, std::size_t> ParseShard(const std::string& text) {
  std::size_t k = 0, n = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%zu/%zu%c", &k, &n, &tail) != 2 || k < 1 || n < 1 || k > n)
    throw UsageError("--shard: expected K/N with 1 <= K <= N (e.g. 3/8), found \"" + text + "\"");
  return {k, n};
}

// Every row's effective options are parsed before any work: a bad cell is the manifest's error.
// The command-line defaults may be incomplete alone (--a-sd with each row's own a): what must
// parse is each row's effective set. A row that fails as the defaults alone fail is the flags'
// error (exit 2 naming the flag, no line); the defaults alone are checked when there is no row.
void CheckRows(const batch::Manifest& m, const batch::SampleCommand& cmd, const batch::OptionSet& defaults) {
  std::string defaults_error;
  try {
    cmd.Check(defaults);
  } catch (const UsageError& e) {
    defaults_error = e.what();
    if (m.samples.empty()) throw;
  }
  for (const auto& s : m.samples) {
    try {
      cmd.Check(batch::Override(defaults, s.options));
    } catch (const UsageError& e) {
      if (e.what() == defaults_error) throw;
      throw InputError({m.source, s.line, 0}, "sample \"" + s.sample + "\": " + e.what());
    }
  }
}

// An unusable --out is exit 2, found before any work.
std::string PrepareOut(const std::string& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (!fs::is_directory(out))
    throw UsageError("--out " + out + ": cannot use as the output directory" + (ec ? ": " + ec.message() : std::string()));
  RemoveStaleTemporaries(out);
  return (fs::path(out) / "results.sqlite").string();
}

void PrintTiming(const batch::RunStats& s, double output_s, double close_s) {
  const double n = double(std::max<std::size_t>(1, s.run));
  std::fprintf(stderr,
               "timing: %zu samples (%zu run, %zu reused), %d jobs, wall %.3f s (+ output %.3f s, + store close %.3f s)\n"
               "  thread-seconds: read %.4f, hash %.4f, parse %.4f, fit %.4f, store %.4f, summaries %.4f, store writer %.4f\n"
               "  per sample run: parse %.1f us, fit %.1f us, store %.1f us, summaries %.1f us\n",
               s.total, s.run, s.reused, s.jobs, s.wall_s, output_s, close_s, s.read_s, s.hash_s, s.parse_s, s.fit_s, s.store_s,
               s.output_s, s.writer_s, 1e6 * s.parse_s / n, 1e6 * s.fit_s / n, 1e6 * s.store_s / n, 1e6 * s.output_s / n);
}

int RunBatch(const BatchCliOptions& c) {
  const batch::SampleCommand* cmd = batch::FindCommand(c.command);
  if (!cmd) throw UsageError("--command: expected " + batch::CommandNames() + ", found \"" + c.command + "\"");
  const batch::OptionSet defaults = Defaults(c);
  if (c.jobs < 0) throw UsageError("--jobs: must be at least 1 (0 = the number of cores)");
  const auto [k, n] = c.shard.empty() ? std::pair<std::size_t, std::size_t>{1, 1} : ParseShard(c.shard);
  const bool dir = fs::is_directory(c.input);
  if (!dir && !fs::exists(c.input)) throw InputError({c.input, 0, 0}, "no such manifest or directory");
  const batch::Manifest m = dir ? batch::ScanDirectory(c.input, c.group_by, c.out) : batch::ReadManifest(c.input, *cmd);
  CheckRows(m, *cmd, defaults);
  auto store_owner = std::make_unique<batch::Store>(PrepareOut(c.out));  // closed (and timed) before the timing line
  batch::Store& store = *store_owner;
  const std::vector<batch::SampleSpec> mine = batch::Shard(m.samples, k, n);
  store.BeginRun({std::string(cmd->name()), batch::ManifestId(m.samples, std::string(cmd->name()), defaults), k, n,
                  m.samples.size()},
                 mine);
  batch::SummaryStream stream(c.out, mine.size());  // the summaries written while the samples finish
  batch::RunOptions ro;
  ro.jobs = c.jobs;
  ro.on_progress = ProgressBar(mine.size());
  ro.on_result = [&stream](std::size_t pos, const batch::SampleRow& row, const batch::SampleResult& r) {
    stream.Add(pos, row, r);
  };
  const batch::RunStats stats = batch::RunSamples(mine, *cmd, defaults, store, ro);
  if (ro.on_progress) EndProgressBar();
  double output_s = 0;
  const int rc = FinishBatch(store, c.out, !c.no_plots, &output_s, &stream);
  const auto close = std::chrono::steady_clock::now();
  store_owner.reset();  // the last commit's checkpoint and the syncs (store.h, Checkpoints)
  const double close_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - close).count();
  if (c.timing) PrintTiming(stats, output_s, close_s);
  return rc;
}

}  // namespace

void SetupBatch(CLI::App* sub, int* exit_code) {
  auto opt = std::make_shared<BatchCliOptions>();
  sub->add_option("input", opt->input, "MANIFEST.csv (sample,file[,group][,option...]) or a directory of exports")->required();
  sub->add_option("--out", opt->out, "Output directory (results.sqlite, summary.csv, summary.jsonl, groups.csv, plots/)")
      ->required();
  sub->add_option("--command", opt->command, "Per-sample command: " + batch::CommandNames())->capture_default_str();
  sub->add_option("--jobs", opt->jobs, "Threads (default 0: the number of cores)")->capture_default_str();
  sub->add_option("--shard", opt->shard, "K/N: take every N-th sample from the K-th (job arrays; see merge)");
  sub->add_option("--group-by", opt->group_by, std::string("Directory input: group rule, ") + batch::kGroupRules)
      ->capture_default_str();
  sub->add_flag("--no-plots", opt->no_plots, "Do not draw the per-group plots");
  sub->add_flag("--timing", opt->timing, "Print where the time went (read, hash, parse, fit, store, output) on stderr");
  for (const batch::OptionSpec& o : batch::AllOptionSpecs()) {
    const std::string help = o.help + " (default of the manifest's " + o.name + " column)";
    if (o.repeatable) sub->add_option(Flag(o.name), opt->repeated[o.name], help + "; repeatable");
    else sub->add_option(Flag(o.name), opt->values[o.name], help);
  }
  sub->callback([opt, exit_code] { *exit_code = RunBatch(*opt); });
}

}  // namespace twistfit::cli
