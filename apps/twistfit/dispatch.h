// apps/twistfit/dispatch.h — from argv to one command of the table (command_table.h).
//
// Contract of RunCommandLine (exit codes of ../shared/docs/cli.md):
// - `twistfit` alone: the list of commands on stderr, exit 2 (a command is required);
// - `twistfit help`, `twistfit --help`: the list on stdout, exit 0; `twistfit help CMD` and
//   `twistfit CMD --help`: that command's options, exit 0; `--version` before or after a
//   command: "twistfit VERSION", exit 0;
// - an unknown command: "unknown command 'fitt'; did you mean 'fit'?" and the list, exit 2; a
//   command documented in ../shared/docs/cli.md but not in this build says so, exit 2;
// - CLI11's parse errors become plain sentences naming the option ("--json was given 2 times;
//   give it once"), exit 2; errors thrown by a command print "twistfit: error: WHAT", exit 2;
//   otherwise the command's own exit code;
// - a command whose row has no setup (command_table.h: the solving commands, in the front executable)
//   is run, `help CMD` included, by exec'ing twistfit-solver with the same argv (same process id,
//   streams and exit code); if it cannot be run, a message naming the paths tried, exit 2.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "command_table.h"

namespace twistfit::cli {

int RunCommandLine(std::span<const Command> commands, int argc, char** argv);

// What RunCommandLine would do first for `CMD ...` and `help CMD` when CMD's row has no setup:
// exec twistfit-solver with the same argv. Returns (silently) when the command is another, or
// the solver cannot be run (RunCommandLine then says why). For the front's start (main.cc): it
// may run before the C++ runtime's static initialisers.
void ExecSolverIfElsewhere(std::span<const Command> commands, int argc, char** argv);

// The candidate closest to `word` by edit distance (insertions, deletions, substitutions and
// swaps of neighbours count 1), if it is within max(1, size/3) edits or `word` is a prefix of
// it; else empty. Ties go to the first candidate.
std::string_view ClosestName(std::string_view word, const std::vector<std::string_view>& candidates);

}  // namespace twistfit::cli
