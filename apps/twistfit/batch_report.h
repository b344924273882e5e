// apps/twistfit/batch_report.h — what `batch` and `merge` share after the samples are done:
// the summaries, one plot per group, the table on stdout, the exit code; and the progress bar.
#pragma once

#include <string>

#include "twistfit/batch/group_stats.h"
#include "twistfit/batch/runner.h"
#include "twistfit/batch/store.h"
#include "twistfit/batch/summary.h"

namespace twistfit::cli {

// Writes DIR/summary.csv, summary.jsonl, groups.csv (batch/summary.h) and, with `plots`,
// DIR/plots/GROUP.svg; prints the group table on stdout. Returns the exit code (../shared/docs/cli.md):
// 0 when every sample is ok, 1 otherwise. *output_s (when given): seconds spent on the output.
// `stream` (when given): the summaries streamed during the run; finished when complete, else
// abandoned and the files regenerated from the store.
int FinishBatch(batch::Store& store, const std::string& out_dir, bool plots, double* output_s,
                batch::SummaryStream* stream = nullptr);

// Removes the temporary files a killed run left in DIR (summary.csv.tmp.PID, ...).
void RemoveStaleTemporaries(const std::string& out_dir);

// A progress bar on stderr when it is a terminal (samples done and failed, rate, time left);
// nothing otherwise. Thread-safe through RunSamples' serialised callback.
batch::RunOptions::ProgressFn ProgressBar(std::size_t total);
void EndProgressBar();

// One group's plot: the fitted curves over the data (torque against twist, every ok sample; at
// most 60 curves, evenly chosen) and mu per sample with its interval, with the group's mean and
// the random-effects prediction band. gnuplot SVG, written atomically. Throws std::runtime_error
// when gnuplot fails.
void WriteGroupPlot(batch::Store& store, const std::string& group, const batch::GroupStatistics& mu,
                    const std::string& svg_path);

}  // namespace twistfit::cli
