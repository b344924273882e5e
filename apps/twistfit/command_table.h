// apps/twistfit/command_table.h — the subcommands, one file each (cmd_NAME.cc), and their registry.
//
// A command is one row of kCommands in main.cc: {name, one-line summary, setup}. main creates
// the CLI11 subcommand under that name and summary and hands it to `setup`, which adds the
// options and a callback that runs the command and stores its exit code in *exit_code.
// Everything else (`twistfit help [CMD]`, "did you mean", --version on every command, plain
// sentences for CLI11's parse errors) comes from the table (dispatch.h). To add a command:
// declare its Setup here and add its row to kCommands.
//
// Start-up (issue 14): the commands that solve (fit, slip, batch, merge) need the solver stack
// (Ceres, glog, gflags, SuiteSparse, ATLAS, libgomp, SQLite, OpenSSL), whose static initialisers
// and size cost start-up. Built with TWISTFIT_SEPARATE_SOLVER (apps/twistfit/CMakeLists.txt),
// they live in a second executable, `twistfit-solver`, from the same main.cc and table; in the
// front executable `twistfit` their row has setup == nullptr and dispatch execs the solver with
// the same arguments (the table stays the one list of commands: `twistfit help` and "did you
// mean" come from it). By default one executable has every setup, and those rows start the
// solver stack's deferred static initialisers first (solver_stack.h, main.cc).
#pragma once

#include <string_view>

// CLI11's App, declared only: main.cc, which holds the table, does not include CLI11, so that its
// file constructs none of CLI11's validators at start (every file that includes CLI11 does: a few
// page faults each; start-up, issue 14). A command's file includes commands.h, which adds CLI11.
namespace CLI {
class App;
}

namespace twistfit::cli {

struct Command {
  std::string_view name;     // what the user types: `twistfit NAME ...`
  std::string_view summary;  // one line for `twistfit help`
  void (*setup)(CLI::App* sub, int* exit_code);  // nullptr: the command runs in twistfit-solver
};

void SetupPredict(CLI::App* sub, int* exit_code);
void SetupInspect(CLI::App* sub, int* exit_code);
void SetupConvert(CLI::App* sub, int* exit_code);
void SetupFit(CLI::App* sub, int* exit_code);
void SetupSlip(CLI::App* sub, int* exit_code);
void SetupBatch(CLI::App* sub, int* exit_code);
void SetupMerge(CLI::App* sub, int* exit_code);
void SetupDem(CLI::App* sub, int* exit_code);

}  // namespace twistfit::cli
