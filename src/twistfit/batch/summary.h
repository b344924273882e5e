// twistfit/batch/summary.h — the batch's output files, regenerated from the store.
//
// DIR/summary.csv: one row per sample in manifest order:
//   sample,group,file,status,message, NAME,NAME_lo,NAME_hi for each of kQuantities, sse,n,model
//   (an empty cell: the quantity was not determined, or the sample failed). A sample without a
//   stored result (a shard of a merge that never ran) has status "not_run".
// DIR/summary.jsonl: one JSON object per line, same order:
//   {"sample","group","file","status","message","report": the command's JSON report or null}.
// DIR/groups.csv: per group (in order of first appearance) and quantity:
//   group,quantity,n,mean,sd,ci95_lo,ci95_hi,n_failed,n_se,re_mean,re_ci95_lo,re_ci95_hi,tau,I2,
//   pi95_lo,pi95_hi — statistics of the samples whose status is ok (group_stats.h); n_failed
//   counts the group's other samples. Samples without a group form the group "".
// Every file is written to a temporary file and renamed (common/atomic_file.h), streamed: memory
// does not grow with the number of samples. Numbers in shortest round-trip form.
//
// Two ways to the same bytes: WriteSummaries() reads the store after the run (merge, and a batch
// whose stream fell back); a batch streams them while it runs (SummaryStream: the rows are
// written as the manifest-order prefix of finished samples grows, so only groups.csv is left
// for after the last fit). Both feed the same SummaryStream with the result as the store gives it
// back (ParseSummaryText of the stored text, or AsStored of a fresh result: result.h), in manifest
// order, so their files are equal.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "twistfit/batch/group_stats.h"
#include "twistfit/batch/store.h"

namespace twistfit::batch {

struct SummaryCounts {
  std::size_t samples = 0, ok = 0, failed = 0, not_run = 0;
  std::vector<std::string> groups;  // in order of first appearance
  std::vector<std::size_t> group_failed;                                // per group: samples not ok
  std::vector<std::array<GroupStatistics, kQuantities.size()>> stats;  // per group, per quantity
};

SummaryCounts WriteSummaries(Store& store, const std::string& out_dir);

// The three files written while the samples finish. Add() may be called from any thread in any
// order: a row is held until every earlier position has come (at most kMaxPending rows wait:
// memory stays flat; past that, or on a write error, the stream gives up and complete() is
// false: the caller then regenerates the files from the store). Per ok sample 120 bytes go to an
// unnamed temporary file for the random-effects second pass (group_stats.h), not to memory.
class SummaryStream {
 public:
  SummaryStream(const std::string& out_dir, std::size_t samples);  // throws when DIR is unwritable
  ~SummaryStream();
  SummaryStream(const SummaryStream&) = delete;
  SummaryStream& operator=(const SummaryStream&) = delete;
  // Sample number pos (0-based, manifest order of this run) with its manifest fields, its stored
  // report (row.report) and r, its result as the store gives it back (ParseSummaryText or
  // AsStored, result.h). Thread-safe.
  void Add(std::size_t pos, const SampleRow& row, const SampleResult& r);
  // Every position came and every row was written.
  bool complete();
  // groups.csv, then all three files renamed into place. Only when complete().
  SummaryCounts Finish();
  // Removes the temporary files (a stream that gave up), so WriteSummaries can start afresh.
  void Abandon();
  static constexpr std::size_t kMaxPending = 512;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The summary file names, for cleaning up the temporary files a killed run left.
inline constexpr const char* kOutputFiles[] = {"summary.csv", "summary.jsonl", "groups.csv"};

// A CSV cell: quoted (RFC 4180) when it holds a comma, a quote, a line break or edge spaces.
std::string CsvCell(const std::string& s);

}  // namespace twistfit::batch
