#include "twistfit/batch/runner.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <mutex>
#include <thread>

#include "twistfit/batch/sha256.h"

namespace twistfit::batch {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The whole file into `out` (reused across samples); false with the reason in *why.
bool ReadBytes(const std::string& path, std::string* out, std::string* why) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    *why = fd < 0 ? std::strerror(errno) : "not a regular file";
    if (fd >= 0) ::close(fd);
    return false;
  }
  out->resize(std::size_t(st.st_size));
  std::size_t got = 0;
  while (got < out->size()) {
    const ssize_t n = ::read(fd, out->data() + got, out->size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += std::size_t(n);
  }
  ::close(fd);
  out->resize(got);
  return true;
}

struct Shared {
  Shared(const std::vector<SampleSpec>& s, const SampleCommand& c, const OptionSet& d, Store& st, const RunOptions& o)
      : samples(s), command(c), defaults(d), store(st), options(o) {}
  const std::vector<SampleSpec>& samples;
  const SampleCommand& command;
  const OptionSet& defaults;
  Store& store;
  const RunOptions& options;
  std::atomic<std::size_t> next{0};
  std::mutex mu;  // guards stats and progress
  RunStats stats;
  Progress progress;
  Clock::time_point start = Clock::now();
};

void Finish(Shared& sh, bool failed, bool reused, const RunStats& local) {
  std::lock_guard<std::mutex> lock(sh.mu);
  RunStats& s = sh.stats;
  s.read_s += local.read_s, s.hash_s += local.hash_s, s.parse_s += local.parse_s;
  s.fit_s += local.fit_s, s.store_s += local.store_s, s.output_s += local.output_s;
  (reused ? s.reused : s.run) += 1;
  s.failed += failed;
  sh.progress.done += 1, sh.progress.failed += failed, sh.progress.reused += reused;
  sh.progress.elapsed_s = Since(sh.start);
  if (sh.options.on_progress) sh.options.on_progress(sh.progress);
}

// Hands sample pos's result to on_result (RunOptions), timed as output. make() gives the result as
// the store gives it back: parsed from the stored text for a reused one, AsStored for a fresh
// one (its text was just written: parsing it back would give the same values, result.h).
template <class Make>
void Report(Shared& sh, std::size_t pos, std::string summary, std::string report, RunStats& t, const Make& make) {
  if (!sh.options.on_result) return;
  const auto c = Clock::now();
  const SampleSpec& s = sh.samples[pos];
  SampleRow row;
  row.idx = s.index, row.sample = s.sample, row.group = s.group, row.file = s.file;
  row.has_result = true, row.summary = std::move(summary), row.report = std::move(report);
  sh.options.on_result(pos, row, make(row));
  t.output_s = Since(c);
}

void Work(Shared& sh) {
  std::string bytes;
  for (std::size_t i; (i = sh.next.fetch_add(1)) < sh.samples.size();) {
    const SampleSpec& s = sh.samples[i];
    RunStats t;
    const OptionSet effective = Override(sh.defaults, s.options);
    const std::string options = CanonicalText(effective);
    auto c = Clock::now();
    std::string why;
    const bool readable = ReadBytes(s.path, &bytes, &why);
    t.read_s = Since(c);
    c = Clock::now();
    const std::string hash = readable ? Sha256Hex(bytes) : "unreadable";
    const std::string key = ResultKey(std::string(sh.command.name()), hash, s.file, options);
    t.hash_s = Since(c);
    if (readable) {
      c = Clock::now();
      auto stored = sh.store.AttachIfStored(s.index, key);
      t.store_s = Since(c);
      if (stored) {
        const bool failed = stored->status != kStatusOk;
        Report(sh, i, std::move(stored->summary), std::move(stored->report), t,
               [](const SampleRow& row) { return ParseSummaryText(row.summary); });
        Finish(sh, failed, true, t);
        continue;
      }
    }
    SampleResult r;
    if (!readable) {
      r.status = "unreadable", r.message = s.file + ": cannot read: " + why;
    } else {
      try {
        r = sh.command.Run(bytes, s.file, effective);
      } catch (const std::exception& e) {
        r = SampleResult{};
        r.status = "error", r.message = s.file + ": " + e.what();
      }
    }
    t.parse_s = r.read_s, t.fit_s = r.work_s;
    c = Clock::now();
    std::string summary = SummaryText(r);
    sh.store.Put(s.index, key, hash, s.file, std::string(sh.command.name()), options, r, summary);
    t.store_s += Since(c);
    Report(sh, i, std::move(summary), std::move(r.report), t, [&r](const SampleRow&) { return AsStored(r); });
    Finish(sh, r.status != kStatusOk, false, t);
  }
}

}  // namespace

int EffectiveJobs(int jobs) {
  if (jobs > 0) return jobs;
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? int(n) : 1;
}

RunStats RunSamples(const std::vector<SampleSpec>& samples, const SampleCommand& command, const OptionSet& defaults,
                    Store& store, const RunOptions& options) {
  Shared sh(samples, command, defaults, store, options);
  sh.progress.total = samples.size();
  const int jobs = std::max(1, std::min<int>(EffectiveJobs(options.jobs), int(std::max<std::size_t>(1, samples.size()))));
  std::vector<std::thread> pool;
  std::exception_ptr failure;
  std::mutex failure_mu;
  for (int j = 0; j < jobs; ++j)
    pool.emplace_back([&] {
      try {
        Work(sh);
      } catch (...) {  // a store failure (disk full): stop everyone, report once
        std::lock_guard<std::mutex> lock(failure_mu);
        if (!failure) failure = std::current_exception();
        sh.next.store(samples.size());
      }
    });
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  const auto flush = Clock::now();
  store.Flush();  // the last group of results (store.h, Group commit)
  sh.stats.store_s += Since(flush);
  sh.stats.writer_s = store.WriterSeconds();
  sh.stats.total = samples.size();
  sh.stats.jobs = jobs;
  sh.stats.wall_s = Since(sh.start);
  return sh.stats;
}

}  // namespace twistfit::batch
