#include "twistfit/batch/summary.h"

#include <array>
#include <filesystem>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "twistfit/batch/group_stats.h"
#include "twistfit/common/atomic_file.h"
#include "twistfit/common/format.h"

namespace twistfit::batch {
namespace {

std::string Num(const std::optional<double>& v) { return v ? FormatDouble(*v) : std::string(); }

struct Group {  // one group's accumulators, per quantity
  std::array<GroupAccumulator, kQuantities.size()> acc;
  std::size_t failed = 0;
};

std::string SummaryHeader() {
  std::string h = "sample,group,file,status,message";
  for (const char* q : kQuantities) h += std::string(",") + q + "," + q + "_lo," + q + "_hi";
  return h + ",sse,n,model\n";
}

std::string SummaryLine(const SampleRow& row, const SampleResult& r) {
  std::string line = CsvCell(row.sample) + "," + CsvCell(row.group) + "," + CsvCell(row.file) + "," + CsvCell(r.status) +
                     "," + CsvCell(r.message);
  for (const Estimate& e : r.estimates) line += "," + Num(e.value) + "," + Num(e.lo) + "," + Num(e.hi);
  line += "," + Num(r.sse) + "," + (r.n ? std::to_string(*r.n) : "") + "," + CsvCell(r.model) + "\n";
  return line;
}

std::string JsonLine(const SampleRow& row, const SampleResult& r) {
  nlohmann::ordered_json j;
  j["sample"] = row.sample, j["group"] = row.group, j["file"] = row.file;
  j["status"] = r.status, j["message"] = r.message;
  std::string s = j.dump();
  s.pop_back();  // the closing brace: the stored report is spliced in verbatim
  return s + ",\"report\":" + (row.report.empty() ? std::string("null") : row.report) + "}\n";
}

SampleResult ResultOf(const SampleRow& row) {
  if (row.has_result) return ParseSummaryText(row.summary);
  SampleResult r;
  r.status = "not_run";
  r.message = "no stored result (an incomplete run or a missing shard)";
  return r;
}

std::string GroupLines(const std::string& name, const Group& g, std::array<GroupStatistics, kQuantities.size()>& stats) {
  std::string out;
  for (std::size_t k = 0; k < kQuantities.size(); ++k) {
    const GroupStatistics s = stats[k] = g.acc[k].Finish();
    out += CsvCell(name) + "," + kQuantities[k] + "," + std::to_string(s.n) + "," + Num(s.mean) + "," + Num(s.sd) + "," +
           Num(s.ci_lo) + "," + Num(s.ci_hi) + "," + std::to_string(g.failed) + "," + std::to_string(s.n_se) + "," +
           Num(s.re_mean) + "," + Num(s.re_ci_lo) + "," + Num(s.re_ci_hi) + "," + Num(s.tau) + "," + Num(s.I2) + "," +
           Num(s.pi_lo) + "," + Num(s.pi_hi) + "\n";
  }
  return out;
}

}  // namespace

std::string CsvCell(const std::string& s) {
  const bool quote = s.find_first_of(",\"\r\n") != std::string::npos ||
                     (!s.empty() && (s.front() == ' ' || s.back() == ' ' || s.front() == '\t' || s.back() == '\t'));
  if (!quote) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

namespace {

// A finished row, formatted, waiting for its turn (or written at once).
struct Pending {
  std::string csv, json, group;
  bool ok = false, not_run = false;
  std::array<std::optional<double>, kQuantities.size()> y, se;
};

Pending MakePending(const SampleRow& row, const SampleResult& r) {
  Pending p{SummaryLine(row, r), JsonLine(row, r), row.group, r.status == kStatusOk, r.status == "not_run", {}, {}};
  for (std::size_t k = 0; k < kQuantities.size(); ++k) p.y[k] = r.estimates[k].value, p.se[k] = r.estimates[k].se;
  return p;
}

// An ok sample's values for the second pass, in the unnamed temporary file.
struct SpillRecord {
  std::uint64_t group = 0;
  std::array<std::uint8_t, kQuantities.size()> has_y{}, has_se{};
  std::array<double, kQuantities.size()> y{}, se{};
};

}  // namespace

struct SummaryStream::Impl {
  Impl(const std::string& dir, std::size_t n)
      : out_dir(dir), total(n), spill(std::tmpfile()) {
    if (!spill) throw std::runtime_error(out_dir + ": cannot create a temporary file for the group statistics");
    csv.emplace((std::filesystem::path(dir) / "summary.csv").string());
    jsonl.emplace((std::filesystem::path(dir) / "summary.jsonl").string());
    csv->Write(SummaryHeader());
  }
  ~Impl() { std::fclose(spill); }
  void Write(const Pending& p);  // the next row in order (mu held)
  void FlushBuffers() {          // the rows gathered so far into the files (a write call per row was 2 % of the run)
    csv->Write(csv_buf), jsonl->Write(json_buf);
    csv_buf.clear(), json_buf.clear();
  }
  static constexpr std::size_t kFlushBytes = 1 << 16;
  void GiveUp(std::string why) {
    failed = std::move(why);
    pending.clear();
  }

  std::string out_dir;
  std::size_t total, next = 0;
  std::optional<AtomicFile> csv, jsonl;
  std::string csv_buf, json_buf;  // rows not yet handed to the files
  std::string failed;  // why the stream gave up; empty while it goes on
  std::map<std::size_t, Pending> pending;
  std::mutex mu;
  SummaryCounts counts;
  std::unordered_map<std::string, std::size_t> index;  // group -> position in groups
  std::vector<Group> groups;
  std::FILE* spill;
};

void SummaryStream::Impl::Write(const Pending& p) {
  csv_buf += p.csv, json_buf += p.json;
  if (csv_buf.size() + json_buf.size() >= kFlushBytes) FlushBuffers();
  const auto [it, fresh] = index.try_emplace(p.group, groups.size());
  if (fresh) groups.emplace_back(), counts.groups.push_back(p.group);
  Group& g = groups[it->second];
  ++counts.samples;
  counts.not_run += p.not_run;
  if (!p.ok) {
    ++counts.failed, ++g.failed;
    return;
  }
  ++counts.ok;
  SpillRecord rec;
  rec.group = it->second;
  for (std::size_t k = 0; k < kQuantities.size(); ++k) {
    if (!p.y[k]) continue;
    g.acc[k].Add(*p.y[k], p.se[k]);
    rec.has_y[k] = 1, rec.y[k] = *p.y[k];
    if (p.se[k]) rec.has_se[k] = 1, rec.se[k] = *p.se[k];
  }
  if (std::fwrite(&rec, sizeof rec, 1, spill) != 1)
    throw std::runtime_error(out_dir + ": cannot write the temporary file of the group statistics");
}

SummaryStream::SummaryStream(const std::string& out_dir, std::size_t samples)
    : impl_(std::make_unique<Impl>(out_dir, samples)) {}
SummaryStream::~SummaryStream() = default;

void SummaryStream::Add(std::size_t pos, const SampleRow& row, const SampleResult& r) {
  const Pending p = MakePending(row, r);  // the formatting, outside the lock
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mu);
  if (!m.failed.empty()) return;
  try {
    if (pos != m.next) {
      if (m.pending.size() >= kMaxPending) return m.GiveUp("more than " + std::to_string(kMaxPending) + " rows waiting");
      m.pending.emplace(pos, p);
      return;
    }
    m.Write(p);
    ++m.next;
    for (auto it = m.pending.begin(); it != m.pending.end() && it->first == m.next; it = m.pending.erase(it), ++m.next)
      m.Write(it->second);
  } catch (const std::exception& e) {  // a full disk: the caller regenerates (and reports) at the end
    m.GiveUp(e.what());
  }
}

bool SummaryStream::complete() {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->failed.empty() && impl_->next == impl_->total;
}

void SummaryStream::Abandon() {
  std::lock_guard<std::mutex> lock(impl_->mu);
  impl_->csv.reset(), impl_->jsonl.reset();  // their temporary files removed
  if (impl_->failed.empty()) impl_->GiveUp("abandoned");
}

SummaryCounts SummaryStream::Finish() {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mu);
  if (!m.failed.empty()) throw std::runtime_error(m.failed);
  if (m.next != m.total)
    throw std::logic_error(m.out_dir + ": the summaries were finished with " + std::to_string(m.next) + " of " +
                           std::to_string(m.total) + " rows");
  bool second = false;
  for (const Group& g : m.groups)
    for (const auto& a : g.acc) second = second || a.needs_second_pass();
  if (second) {  // the random-effects weights need tau^2 first: the values again, from the spill file
    std::rewind(m.spill);
    SpillRecord rec;
    while (std::fread(&rec, sizeof rec, 1, m.spill) == 1)
      for (std::size_t k = 0; k < kQuantities.size(); ++k)
        if (rec.has_y[k])
          m.groups[rec.group].acc[k].AddSecondPass(rec.y[k], rec.has_se[k] ? std::optional<double>(rec.se[k]) : std::nullopt);
    if (std::ferror(m.spill)) throw std::runtime_error(m.out_dir + ": cannot read the temporary file of the group statistics");
  }
  AtomicFile gcsv((std::filesystem::path(m.out_dir) / "groups.csv").string());
  gcsv.Write("group,quantity,n,mean,sd,ci95_lo,ci95_hi,n_failed,n_se,re_mean,re_ci95_lo,re_ci95_hi,tau,I2,pi95_lo,pi95_hi\n");
  SummaryCounts& c = m.counts;
  c.stats.resize(c.groups.size());
  for (std::size_t i = 0; i < c.groups.size(); ++i) {
    c.group_failed.push_back(m.groups[i].failed);
    gcsv.Write(GroupLines(c.groups[i], m.groups[i], c.stats[i]));
  }
  m.FlushBuffers();
  m.csv->Commit();
  m.jsonl->Commit();
  gcsv.Commit();
  return c;
}

SummaryCounts WriteSummaries(Store& store, const std::string& out_dir) {
  SummaryStream stream(out_dir, store.SampleCount());
  std::size_t pos = 0;
  store.ForEachSample([&](const SampleRow& row) { stream.Add(pos++, row, ResultOf(row)); });
  return stream.Finish();
}

}  // namespace twistfit::batch
