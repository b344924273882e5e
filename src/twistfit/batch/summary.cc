#include "twistfit/batch/summary.h"

#include <array>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "twistfit/batch/group_stats.h"
#include "twistfit/common/atomic_file.h"
#include "twistfit/common/format.h"

namespace twistfit::batch {
namespace {

std::string Num(const std::optional<double>& v) { return v ? FormatDouble(*v) : std::string(); }

struct Group {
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

SummaryCounts WriteSummaries(Store& store, const std::string& out_dir) {
  namespace fs = std::filesystem;
  SummaryCounts counts;
  std::map<std::string, Group> groups;
  AtomicFile csv((fs::path(out_dir) / "summary.csv").string());
  AtomicFile jsonl((fs::path(out_dir) / "summary.jsonl").string());
  csv.Write(SummaryHeader());
  store.ForEachSample([&](const SampleRow& row) {
    const SampleResult r = ResultOf(row);
    csv.Write(SummaryLine(row, r));
    jsonl.Write(JsonLine(row, r));
    auto [it, fresh] = groups.try_emplace(row.group);
    if (fresh) counts.groups.push_back(row.group);
    ++counts.samples;
    counts.not_run += r.status == "not_run";
    if (r.status != kStatusOk) {
      ++counts.failed, ++it->second.failed;
      return;
    }
    ++counts.ok;
    for (std::size_t k = 0; k < kQuantities.size(); ++k)
      if (r.estimates[k].value) it->second.acc[k].Add(*r.estimates[k].value, r.estimates[k].se);
  });
  bool second = false;
  for (const auto& [name, g] : groups)
    for (const auto& a : g.acc) second = second || a.needs_second_pass();
  if (second)  // the random-effects weights need tau^2 first: read the stored summaries again
    store.ForEachSample([&](const SampleRow& row) {
      if (!row.has_result) return;
      const SampleResult r = ParseSummaryText(row.summary);
      if (r.status != kStatusOk) return;
      for (std::size_t k = 0; k < kQuantities.size(); ++k)
        if (r.estimates[k].value) groups[row.group].acc[k].AddSecondPass(*r.estimates[k].value, r.estimates[k].se);
    });
  AtomicFile gcsv((fs::path(out_dir) / "groups.csv").string());
  gcsv.Write("group,quantity,n,mean,sd,ci95_lo,ci95_hi,n_failed,n_se,re_mean,re_ci95_lo,re_ci95_hi,tau,I2,pi95_lo,pi95_hi\n");
  counts.stats.resize(counts.groups.size());
  for (const std::string& name : counts.groups) counts.group_failed.push_back(groups[name].failed);
  for (std::size_t i = 0; i < counts.groups.size(); ++i)
    gcsv.Write(GroupLines(counts.groups[i], groups[counts.groups[i]], counts.stats[i]));
  csv.Commit();
  jsonl.Commit();
  gcsv.Commit();
  return counts;
}

}  // namespace twistfit::batch
