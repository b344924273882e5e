// apps/twistfit/commands.h — one Setup function per subcommand (one file each: cmd_NAME.cc).
// Each registers its options on `app` and a callback that runs the command; the callback
// stores the exit code in *exit_code. main() owns the only catch-all (exit code 2).
#pragma once

#include <CLI/CLI.hpp>

namespace twistfit::cli {

void SetupPredict(CLI::App& app, int* exit_code);
void SetupInspect(CLI::App& app, int* exit_code);
void SetupConvert(CLI::App& app, int* exit_code);
void SetupFit(CLI::App& app, int* exit_code);
void SetupSlip(CLI::App& app, int* exit_code);

}  // namespace twistfit::cli
