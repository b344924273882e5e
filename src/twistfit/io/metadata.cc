// Header facts of the exports (Dataset::metadata), vendor spellings -> the standard keys of
// dataset.h (../shared/docs/formats.md: TRIOS 1a/1c header lines, RheoCompass "Project:"/"Test:", RheoWin's
// four header lines).
#include <string>

#include "twistfit/io/internal.h"

namespace twistfit::io {
namespace {

struct KeyName {
  std::string_view vendor;  // normalised (NormalizeName), without a trailing ':'
  std::string_view key;
  std::string_view prefix;  // prepended to the value ("TRIOS " for the version)
};

constexpr KeyName kKeys[] = {
    {"instrument name", "instrument", ""}, {"instrument type", "instrument", ""},
    {"geometry name", "geometry", ""},     {"geometry", "geometry", ""},
    {"rundate", "date", ""},               {"run date", "date", ""},
    {"date / time", "date", ""},           {"sample name", "sample", ""},
    {"substance / sample no", "sample", ""}, {"operator", "operator", ""},
    {"company / operator", "operator", ""}, {"procedure name", "procedure", ""},
    {"trios version", "software", "TRIOS "}, {"project", "project", ""},
    {"projet", "project", ""},             {"projekt", "project", ""},
    {"test", "test", ""},                  {"filename", "source", ""},
};

}  // namespace

void AddMetadata(ReadContext& ctx, std::string_view key, std::string_view value) {
  std::string k = NormalizeName(key);
  if (!k.empty() && k.back() == ':') k.pop_back();
  std::string v(TrimView(value));
  while (!v.empty() && (v.back() == '/' || v.back() == ' ')) v.pop_back();  // "teste5 /": an empty second field
  if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
  if (v.empty()) return;
  for (const auto& kn : kKeys) {
    if (k != kn.vendor) continue;
    for (const auto& [have, unused] : ctx.ds.metadata)
      if (have == kn.key) return;  // the first one wins
    ctx.ds.metadata.emplace_back(std::string(kn.key), std::string(kn.prefix) + v);
    return;
  }
}

}  // namespace twistfit::io
