// Golden JSON, one per command (tests/golden/manifest.json): protects the machine-readable
// output of the CLI (../shared/docs/cli.md) against silent change. Each command runs in the
// source directory; its stdout is parsed and compared key by key with tests/golden/NAME.json
// (golden_json.h: numbers to the entry's relative tolerance, strings exactly, missing and extra
// keys named). After a reviewed change, scripts/update_goldens.sh rewrites the goldens and the
// diff shows what changed. GoldenCompare.* checks that the comparison itself catches changes.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "golden_json.h"
#include "run.h"
#include "shared_data.h"

namespace twistfit::testing {
namespace {

using nlohmann::json;

const std::string kSource = TWISTFIT_SOURCE_DIR;
const std::string kShared = TWISTFIT_SHARED_DIR;

json Manifest() {
  const std::string text = ReadFile(kSource + "/tests/golden/manifest.json");
  return json::parse(text);
}

std::string Substitute(std::string s) {
  for (std::size_t pos; (pos = s.find("${SHARED}")) != std::string::npos;)
    s.replace(pos, 9, kShared);
  return s;
}

// Strings of the output that contain the shared folder get it back as ${SHARED}.
void Unsubstitute(json& j) {
  if (j.is_string()) {
    std::string s = j.get<std::string>();
    for (std::size_t pos; !kShared.empty() && (pos = s.find(kShared)) != std::string::npos;)
      s.replace(pos, kShared.size(), "${SHARED}");
    j = s;
  } else if (j.is_structured()) {
    for (auto& v : j) Unsubstitute(v);
  }
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

RunResult RunInSource(const json& args) {
  std::string words;
  for (const auto& a : args) words += " " + Quote(Substitute(a.get<std::string>()));
  return RunTwistfit(words, Quote(kSource));
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, OutputMatchesKeyByKey) {
  json entry;
  const json manifest = Manifest();
  for (const auto& e : manifest.at("goldens"))
    if (e.at("name") == GetParam()) entry = e;
  ASSERT_FALSE(entry.is_null());
  for (const auto& a : entry.at("args"))
    if (a.get<std::string>().find("${SHARED}") != std::string::npos)
      TWISTFIT_REQUIRE_SHARED(Substitute(a.get<std::string>()), "input of a golden");
  const std::string golden_path = kSource + "/tests/golden/" + GetParam() + ".json";
  const std::string golden_text = ReadFile(golden_path);
  ASSERT_FALSE(golden_text.empty()) << golden_path << " is missing: run scripts/update_goldens.sh "
                                    << GetParam();
  const json want = json::parse(golden_text);
  const RunResult r = RunInSource(entry.at("args"));
  EXPECT_EQ(r.exit_code, entry.at("exit_code").get<int>()) << r.err;
  json got;
  try {
    got = json::parse(r.out);
  } catch (const json::exception& e) {
    FAIL() << "stdout is not JSON (" << e.what() << "):\n" << r.out.substr(0, 400) << "\n" << r.err;
  }
  Unsubstitute(got);
  GoldenTolerance tol;
  tol.rel = entry.at("rel").get<double>();
  tol.abs = entry.at("abs").get<double>();
  for (const auto& p : entry.at("ignore")) tol.ignore.insert(p.get<std::string>());
  std::vector<std::string> diffs;
  CompareJson(want, got, tol, &diffs);
  std::string all;
  for (std::size_t i = 0; i < diffs.size() && i < 40; ++i) all += "  " + diffs[i] + "\n";
  EXPECT_TRUE(diffs.empty()) << diffs.size() << " difference(s) from " << golden_path << ":\n"
                             << all << "(after a reviewed change: scripts/update_goldens.sh "
                             << GetParam() << ")";
}

std::vector<std::string> Names() {
  std::vector<std::string> out;
  const json manifest = Manifest();  // a named object: the loop must not outlive it
  for (const auto& e : manifest.at("goldens")) out.push_back(e.at("name").get<std::string>());
  return out;
}

INSTANTIATE_TEST_SUITE_P(Commands, Golden, ::testing::ValuesIn(Names()),
                         [](const auto& param_info) { return param_info.param; });

// The comparison must report what it claims to: a changed number beyond the tolerance, a
// changed string, a missing key, an extra key, a changed array length, a changed type.
TEST(GoldenCompare, ReportsEveryKindOfDifference) {
  const json want = json::parse(R"({"a": 1.0, "s": "x", "o": {"k": [1, 2]}, "gone": true, "t": 1})");
  GoldenTolerance tol;
  tol.rel = 1e-9;
  std::vector<std::string> d;
  EXPECT_EQ(CompareJson(want, want, tol, &d), 0);
  EXPECT_EQ(CompareJson(want, json::parse(R"({"a": 1.0000000001, "s": "x", "o": {"k": [1, 2]}, "gone": true, "t": 1})"), tol, &d), 0)
      << "within the relative tolerance";
  const json got = json::parse(R"({"a": 1.001, "s": "y", "o": {"k": [1]}, "new": 0, "t": "1"})");
  EXPECT_EQ(CompareJson(want, got, tol, &d), 6);
  const std::string all = [&] {
    std::string s;
    for (const auto& x : d) s += x + "\n";
    return s;
  }();
  for (const char* path : {"/a: number", "/s: ", "/o/k: 1 elements", "/gone: missing", "/new: extra", "/t: string"})
    EXPECT_NE(all.find(path), std::string::npos) << path << " not reported in:\n" << all;
  tol.ignore = {"/a", "/s", "/o", "/gone", "/new", "/t"};
  d.clear();
  EXPECT_EQ(CompareJson(want, got, tol, &d), 0) << "ignored paths are skipped";
}

}  // namespace
}  // namespace twistfit::testing
