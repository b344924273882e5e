// apps/twistfit/commands.h — the subcommands, one file each (cmd_NAME.cc), and their registry.
//
// A command is one row of kCommands in main.cc: {name, one-line summary, setup}. main creates
// the CLI11 subcommand under that name and summary and hands it to `setup`, which adds the
// options and a callback that runs the command and stores its exit code in *exit_code.
// Everything else (`twistfit help [CMD]`, "did you mean", --version on every command, plain
// sentences for CLI11's parse errors) comes from the table (dispatch.h). To add a command:
// declare its Setup here and add its row to kCommands.
#pragma once

#include <string_view>

#include <CLI/CLI.hpp>

namespace twistfit::cli {

struct Command {
  std::string_view name;     // what the user types: `twistfit NAME ...`
  std::string_view summary;  // one line for `twistfit help`
  void (*setup)(CLI::App* sub, int* exit_code);
};

void SetupPredict(CLI::App* sub, int* exit_code);
void SetupInspect(CLI::App* sub, int* exit_code);
void SetupConvert(CLI::App* sub, int* exit_code);
void SetupFit(CLI::App* sub, int* exit_code);
void SetupBatch(CLI::App* sub, int* exit_code);
void SetupMerge(CLI::App* sub, int* exit_code);
void SetupDem(CLI::App* sub, int* exit_code);

}  // namespace twistfit::cli
