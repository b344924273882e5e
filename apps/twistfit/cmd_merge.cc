// twistfit merge — the shard stores of one batch into one DIR (../shared/docs/cli.md, "batch").
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "batch_report.h"
#include "commands.h"
#include "twistfit/batch/store.h"
#include "twistfit/common/error.h"

namespace twistfit::cli {
namespace {

namespace fs = std::filesystem;

struct MergeCliOptions {
  std::vector<std::string> shards;
  std::string out;
  bool no_plots = false;
};

// The shards must be the N shards of one batch (same manifest, command and defaults), each once.
batch::RunInfo CheckShards(const std::vector<std::string>& dirs, std::vector<std::string>* stores) {
  std::optional<batch::RunInfo> first;
  std::set<std::size_t> seen;
  for (const std::string& d : dirs) {
    const std::string path = (fs::path(d) / "results.sqlite").string();
    if (!fs::is_regular_file(path)) throw UsageError(d + ": not a batch output directory (no results.sqlite)");
    const std::optional<batch::RunInfo> info = batch::Store(path).Info();
    if (!info) throw UsageError(d + ": the results store holds no batch run");
    if (!first) first = info;
    if (info->manifest_id != first->manifest_id || info->command != first->command || info->shard_n != first->shard_n)
      throw UsageError(d + ": a shard of another batch than " + dirs[0] +
                       " (the manifest, the command, its options or N of --shard K/N differ)");
    if (!seen.insert(info->shard_k).second)
      throw UsageError(d + ": shard " + std::to_string(info->shard_k) + "/" + std::to_string(info->shard_n) + " given twice");
    stores->push_back(path);
  }
  std::string missing;
  for (std::size_t k = 1; k <= first->shard_n; ++k)
    if (!seen.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(first->shard_n);
  if (!missing.empty()) throw UsageError("missing shard(s) " + missing + " of the batch");
  return {first->command, first->manifest_id, 1, 1, first->total};
}

int RunMerge(const MergeCliOptions& c) {
  std::vector<std::string> stores;
  const batch::RunInfo merged = CheckShards(c.shards, &stores);
  std::error_code ec;
  fs::create_directories(c.out, ec);
  if (!fs::is_directory(c.out)) throw UsageError("--out " + c.out + ": cannot use as the output directory");
  for (const std::string& d : c.shards)
    if (fs::equivalent(d, c.out, ec)) throw UsageError("--out " + c.out + ": is one of the shards; merge into a new directory");
  RemoveStaleTemporaries(c.out);
  batch::Store store((fs::path(c.out) / "results.sqlite").string());
  store.MergeFrom(merged, stores);
  return FinishBatch(store, c.out, !c.no_plots, nullptr);
}

}  // namespace

void SetupMerge(CLI::App* sub, int* exit_code) {
  auto opt = std::make_shared<MergeCliOptions>();
  sub->add_option("shards", opt->shards, "The shards' --out directories")->required();
  sub->add_option("--out", opt->out, "Output directory (the same files as one unsharded run)")->required();
  sub->add_flag("--no-plots", opt->no_plots, "Do not draw the per-group plots");
  sub->callback([opt, exit_code] { *exit_code = RunMerge(*opt); });
}

}  // namespace twistfit::cli
