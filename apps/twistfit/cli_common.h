// apps/twistfit/cli_common.h — small helpers shared by the subcommands.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include "twistfit/common/units.h"

#ifdef TWISTFIT_HAVE_ANALYSIS
#include <vector>

#include "twistfit/analysis/from_dataset.h"
#include "twistfit/io/reader.h"
#endif

namespace twistfit::cli {

// A quantity option given as text ("3.42MPa") and parsed to SI when the command runs, so that
// the error can name the option (UsageError, exit code 2).
struct QuantityOption {
  std::string text;
  Dimension dim = Dimension::kDimensionless;
  std::string name;  // without "--"
  bool given() const { return !text.empty(); }
  double si() const { return ParseQuantity(text, dim, name); }
  std::optional<double> si_if_given() const {
    return given() ? std::optional<double>(si()) : std::nullopt;
  }
};

// A quantity given without a unit is SI. When `text` is such a bare number and its value lies
// outside [lo, hi] (SI), but the same number in a common unit of `d` would lie inside, throws
// UsageError: "--a 5: a number without a unit is in metres, so this is 5 m, outside the range of
// a [1e-5 m, 0.2 m]; did you mean --a 5mm?". Otherwise does nothing (the fit checks its ranges).
void CheckBareNumber(std::string_view option, std::string_view text, Dimension d, double lo, double hi);

// An output file a command will write, checked before any work is done.
struct OutputPath {
  std::string_view option;       // "--json", "-o": named in the message
  const std::string& path;       // empty = not requested
  bool stdout_ok = true;         // may "-" mean stdout? (no for a plot: stdout holds the table)
  const char* program = nullptr;  // the program that writes it, which must be on PATH ("gnuplot")
};

// Checks every requested output up front, so that a bad path fails (UsageError, exit 2) before
// the work and before any other output is written: its directory exists, is a directory and is
// writable; the path is not itself a directory; "-" only where stdout_ok, and at most once; no two
// options name the same file; `program` is on PATH. Message: "--json nodir/r.json: the directory
// \"nodir\" does not exist".
void CheckOutputPaths(std::initializer_list<OutputPath> outputs);

// Writes `content` to stdout when path is "-" or empty, else atomically to `path`.
void WriteOutput(const std::string& path, std::string_view content);

// The report of a command with a human table and a JSON: the table on stdout and the JSON to
// `json_path` (nothing when empty); with json_path "-" the JSON takes stdout and the table stderr.
void WriteTableAndJson(const std::string& table, const std::string& json, const std::string& json_path);

#ifdef TWISTFIT_HAVE_ANALYSIS
// The tests of every file, in file order (each file's steps in its order): the reader options
// finished with --delimiter/--decimal (FinishReadOptions), each file read with --step, the reader's
// warnings printed on stderr, and --P (when given: > 0, else UsageError) replacing the normal
// force. What `fit` and `slip` do with their FILE... arguments. Throws what the reader throws
// (InputError naming file, line, column: exit 2).
std::vector<analysis::TorsionTest> ReadTests(const std::vector<std::string>& files, io::ReadOptions read,
                                             const std::string& delimiter, const std::string& decimal,
                                             const std::string& step, const QuantityOption& P);
#endif

}  // namespace twistfit::cli
