// twistfit/batch/manifest.h — the list of samples a batch works through.
//
// MANIFEST (CSV, comma-separated, RFC 4180 quotes, UTF-8; blank lines and lines starting with
// '#' are skipped). The first row names the columns: `sample` and `file` are required, `group`
// is optional, every other column must be an option of the command (command.h: `a`, `a_sd`,
// `P`, `step`, `bounds`, ...). A cell left empty takes the command-line default. `file` is
// relative to the manifest's directory (or absolute). Errors (InputError, exit 2) name the
// manifest, the line and the column: an unknown column, a missing `sample`/`file` column, a
// repeated column, a row with more cells than the header, an empty sample or file, a sample
// named twice, bytes that are not UTF-8 (the column then is the byte's place in the line).
//
// DIRECTORY (ScanDirectory): every regular file below DIR whose extension is .txt, .csv, .tsv
// or .dat (case-insensitive), in byte order of the relative path, skipping names that start with
// '.' and the directory `exclude` (the batch's own --out). Sample = the relative path without
// its extension. Group, by `rule`:
//   "dir"    — the first directory below DIR (DIR/gala/s01.txt -> "gala"); files directly in
//              DIR have no group;
//   "prefix" — the file name up to its first '_' (gala_s01.txt -> "gala"; none without '_');
//   "none"   — no groups.
// A file name that is not UTF-8 is an InputError naming the file (exit 2).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "twistfit/batch/command.h"

namespace twistfit::batch {

struct SampleSpec {
  std::size_t index = 0;  // 0-based position in the manifest (the order of every output)
  std::string sample, group;
  std::string file;  // as written in the manifest (directory input: relative to DIR)
  std::string path;  // where to read it
  OptionSet options; // the row's own option cells (non-empty)
  std::uint64_t line = 0;  // manifest line (0 for directory input)
};

struct Manifest {
  std::string source;  // the manifest's path or the directory
  std::vector<SampleSpec> samples;
};

// `command` gives the option columns allowed.
Manifest ReadManifest(const std::string& path, const SampleCommand& command);
Manifest ScanDirectory(const std::string& dir, const std::string& rule, const std::string& exclude);

// The group rules of ScanDirectory, for help and errors.
inline constexpr const char* kGroupRules = "dir, prefix, none";

// Every N-th sample from the K-th (K from 1): index % N == K - 1.
std::vector<SampleSpec> Shard(const std::vector<SampleSpec>& samples, std::size_t k, std::size_t n);

// A digest of the whole batch (command, command-line defaults, and the sample, group, file and
// options of every row, in order): the shards of one batch agree on it, and `merge` checks it.
std::string ManifestId(const std::vector<SampleSpec>& samples, const std::string& command,
                       const OptionSet& defaults);

}  // namespace twistfit::batch
