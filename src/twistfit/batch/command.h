// twistfit/batch/command.h — the per-sample commands a batch can run, selectable by name.
//
// Contract: a SampleCommand is a pure, thread-safe function (file bytes, effective options) ->
// SampleResult (result.h): it never throws for a bad sample (the failure is the result's status
// and message) and keeps no state between calls. Options are text, as on the command line
// ("5mm", "20N", "mu=0.1:1"), under the names the manifest's columns and the batch command's
// flags share (`a_sd` in a manifest is `--a-sd` on the command line). Check() parses them all and
// throws UsageError naming the option: the batch calls it for every row before any work, so a
// bad value is a manifest error with its line (exit 2), never a failed sample.
//
// Registry: "fit" (analysis::FitTorsion, fit_command.cc) and "slip" (analysis::SlipAnalysis,
// slip_command.cc). Adding a command is one entry in AllCommands() (command.cc).
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "twistfit/batch/result.h"

namespace twistfit::batch {

// name -> text, sorted by name, at most one entry per name, no empty values.
using OptionSet = std::vector<std::pair<std::string, std::string>>;

// `base` with every entry of `over` replacing (or adding) the entry of the same name.
OptionSet Override(const OptionSet& base, const OptionSet& over);
// "name=value\n" per entry: the options' part of a result's key.
std::string CanonicalText(const OptionSet& o);

struct OptionSpec {
  std::string name;  // manifest column; the flag is "--" + name with '_' -> '-'
  std::string help;
  bool repeatable = false;  // NAME=V entries; several joined by ';' (a manifest cell: "mu=0.1:1;G=1e5:1e8")
};

class SampleCommand {
 public:
  virtual ~SampleCommand() = default;
  virtual std::string_view name() const = 0;
  virtual const std::vector<OptionSpec>& options() const = 0;
  virtual void Check(const OptionSet& options) const = 0;  // throws UsageError
  virtual SampleResult Run(std::string_view bytes, const std::string& path, const OptionSet& options) const = 0;
};

// Every registered command, in registry order.
const std::vector<const SampleCommand*>& AllCommands();
// The options of every command, each name once (the batch command's flags).
std::vector<OptionSpec> AllOptionSpecs();
// The command called `name`, or nullptr.
const SampleCommand* FindCommand(std::string_view name);
std::string CommandNames();  // "fit" or "fit, slip" (for help and errors)

// The registry's entries (defined next to each command).
const SampleCommand& FitCommand();
const SampleCommand& SlipCommand();

}  // namespace twistfit::batch
