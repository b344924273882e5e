// The results store on SQLite (the C API, behind this file only).
#include "twistfit/batch/store.h"

#include <sqlite3.h>

#include "twistfit/batch/sha256.h"

namespace twistfit::batch {
namespace {

// A prepared statement, finalized on scope exit.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK)
      throw StoreError(std::string("results store: ") + sqlite3_errmsg(db) + " in: " + sql);
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& Bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.data(), int(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& BindBlob(int i, const std::string& v) {
    sqlite3_bind_blob(s_, i, v.data(), int(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& Bind(int i, std::int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  bool Step() {  // true: a row is available
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw StoreError(std::string("results store: ") + sqlite3_errmsg(db_));
  }
  std::string Text(int col) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_blob(s_, col));
    return p ? std::string(p, std::size_t(sqlite3_column_bytes(s_, col))) : std::string();
  }
  void Reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  bool Null(int col) const { return sqlite3_column_type(s_, col) == SQLITE_NULL; }
  std::int64_t Int(int col) const { return sqlite3_column_int64(s_, col); }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

constexpr const char* kSchemaSql = R"sql(
CREATE TABLE IF NOT EXISTS meta(name TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS results(key TEXT PRIMARY KEY, command TEXT NOT NULL, content_hash TEXT NOT NULL,
  file TEXT NOT NULL, options TEXT NOT NULL, status TEXT NOT NULL, message TEXT NOT NULL,
  summary TEXT NOT NULL, report TEXT NOT NULL, curve BLOB NOT NULL);
CREATE TABLE IF NOT EXISTS samples(idx INTEGER PRIMARY KEY, sample TEXT NOT NULL, grp TEXT NOT NULL,
  file TEXT NOT NULL, result_key TEXT);
)sql";

void SetMeta(sqlite3* db, const std::string& name, const std::string& value) {
  Stmt(db, "INSERT OR REPLACE INTO meta(name, value) VALUES(?1, ?2)").Bind(1, name).Bind(2, value).Step();
}

std::optional<std::string> GetMeta(sqlite3* db, const std::string& name) {
  Stmt s(db, "SELECT value FROM meta WHERE name = ?1");
  s.Bind(1, name);
  if (!s.Step()) return std::nullopt;
  return s.Text(0);
}

void PutInfo(sqlite3* db, const RunInfo& info) {
  SetMeta(db, "command", info.command);
  SetMeta(db, "manifest_id", info.manifest_id);
  SetMeta(db, "shard", std::to_string(info.shard_k) + "/" + std::to_string(info.shard_n));
  SetMeta(db, "total", std::to_string(info.total));
}

}  // namespace

// The statements every sample uses, prepared once: the look-up on its own connection (the
// fitting threads), the writes on the writer's.
struct Store::Statements {
  Statements(sqlite3* db, sqlite3* look_db)
      : lookup(look_db, "SELECT status, summary, report FROM results WHERE key = ?1"),
        attach(db, "UPDATE samples SET result_key = ?1 WHERE idx = ?2"),
        insert(db, "INSERT OR REPLACE INTO results(key, command, content_hash, file, options, status, message, summary, "
                   "report, curve) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)"),
        begin(db, "BEGIN IMMEDIATE"),
        commit(db, "COMMIT") {}
  Stmt lookup, attach, insert, begin, commit;
};

// A queued write: a result with the sample it belongs to, or (attach_only) a sample whose result
// was found stored.
struct Store::Row {
  std::size_t idx = 0;
  std::string key;
  bool attach_only = false;
  std::string content_hash, file, command, options, status, message, summary, report, curve;
};

std::string ResultKey(const std::string& command, const std::string& content_hash, const std::string& file,
                      const std::string& options) {
  Sha256 h;
  for (const std::string* s : {&command, &content_hash, &file, &options}) {
    h.Update(std::to_string(s->size()) + ":");
    h.Update(*s);
  }
  h.Update(kResultSchema);
  return h.HexDigest();
}

Store::Store(const std::string& path) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX, nullptr) !=
      SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(path + ": cannot open the results store: " + msg);
  }
  sqlite3_busy_timeout(db_, 10000);
  try {
    Exec("PRAGMA journal_mode=WAL");
    Exec("PRAGMA synchronous=NORMAL");
    Exec(kSchemaSql);
    const auto schema = GetMeta(db_, "schema");
    if (schema && *schema != kResultSchema)
      throw StoreError(path + ": a results store of another schema (" + *schema + "; this twistfit writes " +
                       kResultSchema + "); use a new --out");
    if (!schema) SetMeta(db_, "schema", kResultSchema);
    if (sqlite3_open_v2(path.c_str(), &look_db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK)
      throw StoreError(look_db_ ? sqlite3_errmsg(look_db_) : "out of memory");
    sqlite3_busy_timeout(look_db_, 10000);
    st_ = std::make_unique<Statements>(db_, look_db_);
    sqlite3_wal_hook(db_, &Store::WalHook, this);  // replaces SQLite's autocheckpoint (store.h, Checkpoints)
  } catch (const StoreError& e) {
    sqlite3_close(look_db_);
    sqlite3_close(db_);
    db_ = look_db_ = nullptr;
    const std::string what = e.what();
    throw StoreError(what.find(path) == 0 ? what : path + ": not a usable results store (" + what + ")");
  }
}

Store::~Store() {
  {
    std::lock_guard<std::mutex> q(q_mu_);
    stop_ = true;
  }
  q_wake_.notify_all();
  if (writer_.joinable()) writer_.join();  // it writes what is queued first, each group committed
  st_.reset();  // statements first: sqlite3_close refuses a connection with live statements
  sqlite3_close(look_db_);
  sqlite3_close(db_);  // the last connection: it checkpoints the rest of the log and removes it
}

// A failed write leaves its transaction open (a failed COMMIT too): every row of the open group
// is dropped, and a rerun computes them again. Errors of the ROLLBACK itself are left alone.
void Store::RollbackLocked() {
  sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
}

void Store::Drain() {
  std::unique_lock<std::mutex> q(q_mu_);
  flush_ = true;
  q_wake_.notify_one();
  q_done_.wait(q, [this] { return (queue_.empty() && !busy_) || !error_.empty(); });
  flush_ = false;
  if (!error_.empty()) throw StoreError(error_);
}

std::unique_lock<std::mutex> Store::Quiet() {
  Drain();
  return std::unique_lock<std::mutex>(mu_);
}

void Store::Flush() { Quiet(); }

double Store::WriterSeconds() {
  std::lock_guard<std::mutex> q(q_mu_);
  return writer_s_;
}

int Store::WalHook(void* store, sqlite3*, const char*, int pages) {
  static_cast<Store*>(store)->wal_pages_ = pages;
  return SQLITE_OK;
}

void Store::Enqueue(Row row) {
  std::unique_lock<std::mutex> q(q_mu_);
  if (!writer_.joinable()) writer_ = std::thread([this] { Writer(); });
  q_done_.wait(q, [this] { return queue_.size() < kMaxQueued || !error_.empty(); });
  if (!error_.empty()) throw StoreError(error_);
  queue_.push_back(std::move(row));
  if (queue_.size() == kWakeRows) q_wake_.notify_one();  // else the writer's timer: one wake-up per group
}

// Writes `rows` as one transaction, then, when the log holds kCheckpointPages, copies the log
// into the database and starts it over (RESTART: it waits for a look-up in progress, microseconds).
// Errors of the checkpoint are left alone: the log grows until a later one.
void Store::WriteLocked(const std::vector<Row>& rows) {
  Statements& st = *st_;
  st.begin.Reset();
  st.begin.Step();
  for (const Row& r : rows) {
    if (!r.attach_only) {
      Stmt& ins = st.insert;
      ins.Reset();
      ins.Bind(1, r.key).Bind(2, r.command).Bind(3, r.content_hash).Bind(4, r.file).Bind(5, r.options).Bind(6, r.status);
      ins.Bind(7, r.message).Bind(8, r.summary).Bind(9, r.report).BindBlob(10, r.curve).Step();
    }
    st.attach.Reset();
    st.attach.Bind(1, r.key).Bind(2, std::int64_t(r.idx)).Step();
  }
  st.commit.Reset();
  st.commit.Step();
  if (wal_pages_ >= kCheckpointPages) sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_RESTART, nullptr, nullptr);
}

// The writer thread: every kCommitInterval (sooner when kWakeRows rows wait, or Drain asks) it
// takes every queued row and writes them (mu_ held, the queue free for the fitting threads
// meanwhile). A failed write is kept in error_ (Enqueue, Drain and the readers throw it) and
// drops the queue: the batch stops (exit 2).
void Store::Writer() {
  using Clock = std::chrono::steady_clock;
  std::unique_lock<std::mutex> q(q_mu_);
  std::vector<Row> rows;
  while (true) {
    q_wake_.wait_for(q, kCommitInterval,
                     [this] { return stop_ || (!queue_.empty() && (flush_ || queue_.size() >= kWakeRows)); });
    if (queue_.empty()) {
      if (stop_) return;
      continue;
    }
    rows.clear();
    rows.swap(queue_);
    busy_ = true;
    q.unlock();
    q_done_.notify_all();
    const auto t0 = Clock::now();
    std::string err;
    {
      std::lock_guard<std::mutex> lock(mu_);
      try {
        WriteLocked(rows);
      } catch (const StoreError& e) {
        err = e.what();
        RollbackLocked();
      }
    }
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    q.lock();
    writer_s_ += dt;
    busy_ = false;
    if (!err.empty() && error_.empty()) error_ = err, queue_.clear();
    q_done_.notify_all();
  }
}

void Store::Exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw StoreError("results store: " + msg);
  }
}

void Store::BeginRun(const RunInfo& info, const std::vector<SampleSpec>& samples) {
  const auto lock = Quiet();
  Exec("BEGIN IMMEDIATE");
  try {
    Exec("DELETE FROM samples");
    Stmt ins(db_, "INSERT INTO samples(idx, sample, grp, file, result_key) VALUES(?1, ?2, ?3, ?4, NULL)");
    for (const auto& s : samples) {
      ins.Bind(1, std::int64_t(s.index)).Bind(2, s.sample).Bind(3, s.group).Bind(4, s.file).Step();
      ins.Reset();
    }
    PutInfo(db_, info);
    Exec("COMMIT");
  } catch (...) {
    RollbackLocked();
    throw;
  }
}

std::optional<RunInfo> Store::Info() {
  const auto lock = Quiet();
  const auto command = GetMeta(db_, "command");
  if (!command) return std::nullopt;
  RunInfo info;
  info.command = *command;
  info.manifest_id = GetMeta(db_, "manifest_id").value_or("");
  const std::string shard = GetMeta(db_, "shard").value_or("1/1");
  info.shard_k = std::stoul(shard.substr(0, shard.find('/')));
  info.shard_n = std::stoul(shard.substr(shard.find('/') + 1));
  info.total = std::stoul(GetMeta(db_, "total").value_or("0"));
  return info;
}

std::optional<Store::Stored> Store::AttachIfStored(std::size_t idx, const std::string& key) {
  std::optional<Stored> stored;
  {
    std::lock_guard<std::mutex> look(look_mu_);
    Stmt& q = st_->lookup;
    q.Reset();
    q.Bind(1, key);
    if (q.Step()) stored = Stored{q.Text(0), q.Text(1), q.Text(2)};
    q.Reset();  // ends the read: a reader left open would keep the log from starting over
  }
  if (!stored) return std::nullopt;
  Row row;
  row.idx = idx, row.key = key, row.attach_only = true;
  Enqueue(std::move(row));
  return stored;
}

void Store::Put(std::size_t idx, const std::string& key, const std::string& content_hash, const std::string& file,
                const std::string& command, const std::string& options, const SampleResult& r,
                const std::string& summary) {
  Enqueue(Row{idx, key, false, content_hash, file, command, options, r.status, r.message, summary, r.report,
              CurveBlob(r.curve)});
}

std::size_t Store::SampleCount() {
  const auto lock = Quiet();
  Stmt s(db_, "SELECT count(*) FROM samples");
  s.Step();
  return std::size_t(s.Int(0));
}

void Store::ForEachSample(const std::function<void(const SampleRow&)>& f) {
  const auto lock = Quiet();
  Stmt s(db_, "SELECT s.idx, s.sample, s.grp, s.file, r.key, r.summary, r.report FROM samples s "
              "LEFT JOIN results r ON r.key = s.result_key ORDER BY s.idx");
  SampleRow row;
  while (s.Step()) {
    row.idx = std::size_t(s.Int(0));
    row.sample = s.Text(1), row.group = s.Text(2), row.file = s.Text(3);
    row.has_result = !s.Null(4);
    row.summary = s.Text(5), row.report = s.Text(6);
    f(row);
  }
}

void Store::ForEachCurve(const std::string& group,
                         const std::function<void(const std::string& sample, const Curve&)>& f) {
  const auto lock = Quiet();
  Stmt s(db_, "SELECT s.sample, r.curve FROM samples s JOIN results r ON r.key = s.result_key "
              "WHERE s.grp = ?1 AND r.status = 'ok' ORDER BY s.idx");
  s.Bind(1, group);
  while (s.Step()) f(s.Text(0), ParseCurveBlob(s.Text(1)));
}

void Store::MergeFrom(const RunInfo& merged, const std::vector<std::string>& shard_stores) {
  const auto lock = Quiet();
  Exec("DELETE FROM samples");
  for (const std::string& other : shard_stores) {
    Stmt(db_, "ATTACH DATABASE ?1 AS shard").Bind(1, other).Step();
    try {
      Exec("BEGIN IMMEDIATE");
      Exec("INSERT OR IGNORE INTO results SELECT * FROM shard.results");
      Exec("INSERT INTO samples SELECT * FROM shard.samples");
      Exec("COMMIT");
    } catch (...) {
      RollbackLocked();
      sqlite3_exec(db_, "DETACH DATABASE shard", nullptr, nullptr, nullptr);
      throw;
    }
    Exec("DETACH DATABASE shard");
  }
  PutInfo(db_, merged);
}

}  // namespace twistfit::batch
