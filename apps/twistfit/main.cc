// twistfit — contact parameters of fruit from rotational rheometer logs.
// Thin main: parse, dispatch to one subcommand, map errors to exit codes (docs/cli.md):
// 0 success, 1 the job ran but some of it failed, 2 bad usage or unreadable input.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "twistfit/common/error.h"
#include "twistfit/common/heap.h"

int main(int argc, char** argv) {
  twistfit::KeepFreedMemory();  // heap.h: a fit's working set would otherwise be refaulted per fit
  CLI::App app{"twistfit: torsion of fruit in contact -> DEM contact parameters"};
  app.set_version_flag("--version", "twistfit " TWISTFIT_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  twistfit::cli::SetupPredict(app, &exit_code);
#ifdef TWISTFIT_HAVE_IO
  twistfit::cli::SetupInspect(app, &exit_code);
  twistfit::cli::SetupConvert(app, &exit_code);
#endif
#ifdef TWISTFIT_HAVE_ANALYSIS
  twistfit::cli::SetupFit(app, &exit_code);
  twistfit::cli::SetupSlip(app, &exit_code);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twistfit: error: %s\n", e.what());
    return 2;
  }
  return exit_code;
}
