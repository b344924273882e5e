// twistfit/batch/runner.h — runs a batch's samples on a pool of threads, into the store.
//
// Contract: every sample is processed once: its file is read, hashed (SHA-256), and its key
// (store.h) looked up; a stored result is reused, else the command runs and the result is
// committed to the store before the next sample is taken up. Outputs never depend on the
// scheduling: they are made from the stored text, in manifest order (summary.h). A sample never
// stops the batch: an exception in a command becomes status "error" with its message.
// Threads: `jobs` (0 = std::thread::hardware_concurrency()). Memory: one file's bytes and one
// fit per thread, nothing per finished sample.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "twistfit/batch/command.h"
#include "twistfit/batch/manifest.h"
#include "twistfit/batch/store.h"

namespace twistfit::batch {

struct Progress {
  std::size_t total = 0, done = 0, failed = 0, reused = 0;
  double elapsed_s = 0;
};

struct RunOptions {
  int jobs = 0;
  // Called after each sample (from worker threads, one at a time): keep it cheap.
  using ProgressFn = std::function<void(const Progress&)>;
  ProgressFn on_progress;
  // Called once per sample when its result is in the store (from the worker threads, concurrently,
  // in any order): pos = its position in `samples`, row = its manifest fields with the stored text,
  // r = the result exactly as the store gives it back: ParseSummaryText(row.summary) for a reused
  // result, AsStored(result) for a fresh one (the same values without parsing back the text just
  // written: result.h). The batch streams its summaries through it (summary.h, SummaryStream).
  using ResultFn = std::function<void(std::size_t pos, const SampleRow& row, const SampleResult& r)>;
  ResultFn on_result;
};

// Seconds summed over the threads, per phase (the benchmark's breakdown), and counts.
struct RunStats {
  std::size_t total = 0, run = 0, reused = 0, failed = 0;
  int jobs = 1;
  double read_s = 0, hash_s = 0, parse_s = 0, fit_s = 0, store_s = 0, output_s = 0, wall_s = 0;  // output_s: on_result
  double writer_s = 0;  // the store's writer thread (Store::WriterSeconds); store_s: the fitting threads' part
};

RunStats RunSamples(const std::vector<SampleSpec>& samples, const SampleCommand& command, const OptionSet& defaults,
                    Store& store, const RunOptions& options);

// The number of threads RunSamples uses for `jobs`.
int EffectiveJobs(int jobs);

}  // namespace twistfit::batch
