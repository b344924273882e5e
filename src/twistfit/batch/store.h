// twistfit/batch/store.h — the results store of a batch: DIR/results.sqlite (SQLite, WAL).
//
// Tables:
//   results(key PRIMARY KEY, command, content_hash, file, options, status, message, summary,
//           report, curve) — one row per finished sample, committed as it finishes. key =
//           SHA-256 of (result schema, command, the file's content hash, its name as written in
//           the manifest (messages name it), the effective options). A result is reused whenever
//           the same key comes up again: a rerun, a resumed run, another manifest.
//   samples(idx PRIMARY KEY, sample, grp, file, result_key) — the current run's samples (its
//           shard's), in manifest order; result_key is set when the sample's result is known.
//   meta(name PRIMARY KEY, value) — schema, command, manifest id, shard "K/N", total samples.
// Durability: journal_mode=WAL, synchronous=NORMAL: a committed row survives the process being
// killed at any moment (SIGKILL); only a power loss may drop the last commits.
// One writer: Put() and AttachIfStored() only queue their rows (at most kMaxQueued wait: memory
// stays flat); a writer thread, started by the first of them, writes them on the store's
// connection. So the fitting threads never wait for SQLite's writes, commits or checkpoints,
// nor for each other's (they did, behind one mutex); look-ups run on a second connection, in
// parallel with the writer. A look-up does not see rows still queued: a result that comes up
// twice in one run may be computed twice (same key, same result).
// Group commit: every kCommitInterval (sooner when kWakeRows rows wait, and at Flush() and on
// destruction) the writer takes every queued row and commits them as one transaction (the
// fitting threads wake it once per group, not once per row). So a finished sample is on disk
// within about 50 ms (plus a write or checkpoint in progress: a few ms); a SIGKILL loses at most
// the rows of the last 50 ms, which a rerun computes again (results are pure functions of the
// key, so the outputs stay byte-identical).
// One commit per sample cost ~0.5 ms under load, as much as a fit; one per 50 ms is noise.
// Two processes writing one store at once are not supported (SQLite would serialise them, the
// samples table would not).
// Checkpoints: after a commit that leaves kCheckpointPages pages in the log, the writer copies the
// log into the database and starts it over (a RESTART checkpoint): the log stays near 1 MB, so
// closing the store copies, syncs and removes little (the log had grown to the whole run,
// ~10 MB for 1000 samples, and its removal alone cost ~10 ms at the end of a run).
// Errors: StoreError (an unusable DIR: not SQLite, another schema, a full disk) -> exit 2.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "twistfit/batch/manifest.h"
#include "twistfit/batch/result.h"

struct sqlite3;

namespace twistfit::batch {

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kResultSchema = "twistfit.batch/1";

struct RunInfo {
  std::string command, manifest_id;
  std::size_t shard_k = 1, shard_n = 1, total = 0;  // total: samples in the whole manifest
};

// One sample joined with its stored result (status "not_run" when it has none yet).
struct SampleRow {
  std::size_t idx = 0;
  std::string sample, group, file;
  bool has_result = false;
  std::string summary, report;  // SummaryText, the command's report
};

class Store {
 public:
  explicit Store(const std::string& path);  // opens or creates; StoreError when unusable
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  // Replaces the samples table and the meta entries with this run's (one transaction).
  void BeginRun(const RunInfo& info, const std::vector<SampleSpec>& samples);
  std::optional<RunInfo> Info();  // of the last BeginRun; nullopt for a new store

  // Marks sample idx as having the stored result `key` and returns it (status, SummaryText,
  // report); nullopt (and no change) when there is no such result.
  struct Stored {
    std::string status, summary, report;
  };
  std::optional<Stored> AttachIfStored(std::size_t idx, const std::string& key);
  // Stores a result (summary = SummaryText(r), made by the caller) and attaches it to sample idx:
  // queued for the writer, committed with its neighbours in time within kCommitInterval (see Group
  // commit above). Throws the writer's StoreError, if it had one.
  void Put(std::size_t idx, const std::string& key, const std::string& content_hash, const std::string& file,
           const std::string& command, const std::string& options, const SampleResult& r, const std::string& summary);
  // Waits for the queued rows and commits them (RunSamples calls it at the end; every reader
  // calls it first). Throws the writer's StoreError, if it had one.
  void Flush();
  // Seconds the writer thread spent writing, committing and checkpointing (the --timing breakdown).
  double WriterSeconds();
  static constexpr std::chrono::milliseconds kCommitInterval{50};
  static constexpr int kCheckpointPages = 256;  // 1 MB of log
  static constexpr std::size_t kWakeRows = 64;    // queued rows that wake the writer before its timer
  static constexpr std::size_t kMaxQueued = 256;  // rows of ~10 KB

  // The number of samples (of the last BeginRun or MergeFrom).
  std::size_t SampleCount();
  // Every sample in manifest order, with its result's text.
  void ForEachSample(const std::function<void(const SampleRow&)>& f);
  // The curve of every sample of `group` whose status is ok, in manifest order.
  void ForEachCurve(const std::string& group, const std::function<void(const std::string& sample, const Curve&)>& f);

  // merge: replaces the samples with those of the shard stores, copies their results (a result
  // already here is kept: same key, same result) and sets `merged` as this store's meta.
  void MergeFrom(const RunInfo& merged, const std::vector<std::string>& shard_stores);

 private:
  struct Row;
  struct Statements;
  void Exec(const char* sql);
  void Enqueue(Row row);  // for the writer; waits while kMaxQueued rows wait
  void Drain();           // waits until the writer has written every queued row (mu_ not held)
  std::unique_lock<std::mutex> Quiet();  // Drain, then mu_ held (every group is committed by then)
  void Writer();          // the writer thread's loop
  void WriteLocked(const std::vector<Row>& rows);  // one transaction, then a checkpoint when due (mu_ held)
  void RollbackLocked();  // drops the open transaction after a failed write (mu_ held)
  static int WalHook(void* store, sqlite3*, const char*, int pages);  // after each commit (mu_ held)

  sqlite3* db_ = nullptr;       // the writes (the writer thread during a run) and the readers; mu_
  sqlite3* look_db_ = nullptr;  // AttachIfStored's look-ups; look_mu_
  std::unique_ptr<Statements> st_;
  std::string path_;
  std::mutex mu_, look_mu_;
  int wal_pages_ = 0;    // pages in the log after the last commit (WalHook); mu_
  std::mutex q_mu_;  // guards the rest
  std::condition_variable q_wake_, q_done_;  // the writer: rows came / rows taken or written
  std::vector<Row> queue_;
  bool busy_ = false, stop_ = false, flush_ = false;
  std::string error_;  // the writer's failure, thrown by every later call
  double writer_s_ = 0;
  std::thread writer_;
};

// The key of a result (see the table above).
std::string ResultKey(const std::string& command, const std::string& content_hash, const std::string& file,
                      const std::string& options);

}  // namespace twistfit::batch
