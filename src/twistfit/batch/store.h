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
// Group commit: Put() adds its row to an open transaction, committed at most kCommitInterval
// after its first row (by the next Put, or by a background thread when no Put comes), at Flush()
// and on destruction. So a finished sample is on disk within about 50 ms (when no Put comes and
// the background thread is in a checkpoint, after it: a few ms more); a SIGKILL loses at
// most the rows of the last 50 ms, which a rerun computes again (results are pure functions of
// the key, so the outputs stay byte-identical). One commit per sample cost ~0.5 ms under load,
// as much as a fit; one per 50 ms is noise. One Store object is shared by the runner's threads (a
// mutex serialises the calls); two processes writing one store at once are not supported (SQLite
// would serialise them, the samples table would not).
// Checkpoints: the fitting threads never copy the log into the database. Once the log holds
// kCheckpointPages pages, the background thread does it (a PASSIVE checkpoint on a second
// connection, outside the mutex: the fits and commits go on meanwhile), so closing the store
// after a run copies and syncs only the last few pages (it had copied the whole run's log,
// ~10 MB for 1000 samples, with two fsyncs, on the critical path).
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
  // Stores a result (summary = SummaryText(r), made by the caller outside the store's lock) and
  // attaches it to sample idx (one transaction with its neighbours in time, committed within
  // kCommitInterval: see Group commit above).
  void Put(std::size_t idx, const std::string& key, const std::string& content_hash, const std::string& file,
           const std::string& command, const std::string& options, const SampleResult& r, const std::string& summary);
  // Commits what Put() left open (RunSamples calls it at the end; every reader calls it first).
  void Flush();
  static constexpr std::chrono::milliseconds kCommitInterval{50};
  static constexpr int kCheckpointPages = 256;  // 1 MB of log
  // The log keeps growing while commits follow each other (each checkpoint copies only the new
  // pages, but a log restarts only when nothing is open): at this size the background thread
  // checkpoints between two transactions, holding the mutex for the last few pages.
  static constexpr int kRestartPages = 4096;  // 16 MB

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
  void Exec(const char* sql);
  void BeginLocked();   // opens the group's transaction unless open (mu_ held); starts the flusher
  void CommitLocked();  // commits the open transaction, if any (mu_ held)
  void RollbackLocked();  // drops the open transaction after a failed write (mu_ held)
  void Flusher();       // the background thread's loop
  void Checkpoint();    // a PASSIVE checkpoint on ckpt_db_ (the flusher, mu_ not held)
  static int WalHook(void* store, sqlite3*, const char*, int pages);  // after each commit (mu_ held)
  struct Statements;
  sqlite3* db_ = nullptr;
  std::unique_ptr<Statements> st_;
  std::string path_;
  std::mutex mu_;
  bool in_txn_ = false, stop_ = false, checkpoint_wanted_ = false;
  int wal_pages_ = 0;  // pages in the log after the last commit (WalHook)
  sqlite3* ckpt_db_ = nullptr;  // the flusher's own connection, for checkpoints
  std::string deferred_error_;  // a commit of the flusher that failed: thrown by the next call
  std::chrono::steady_clock::time_point txn_start_;
  std::condition_variable wake_;
  std::thread flusher_;  // started by the first Put
};

// The key of a result (see the table above).
std::string ResultKey(const std::string& command, const std::string& content_hash, const std::string& file,
                      const std::string& options);

}  // namespace twistfit::batch
