// The solver stack's static initialisers are deferred to the commands that solve (start-up,
// issue 14; apps/twistfit/solver_stack.h, cmake/solver_stack_init.ld). Protects both sides:
// - a command that does not solve (`--version`, `help`, `predict`) does not run them: the
//   start-up gain (it fails if the linker script stops matching the archives);
// - a command that solves (`fit`, and `help fit`, which builds fit's options) runs them before
//   its own code, so glog, gflags, libgfortran and libgomp start as they would at load time (it
//   fails if the deferred initialisers are dropped or run too late, after the fit).
// The witness is libgomp's: with OMP_DISPLAY_ENV=true its initialiser (env.o, initialize_env)
// prints "OPENMP DISPLAY ENVIRONMENT BEGIN" to stderr; libgomp.a is linked (ATLAS) wherever the
// deferral is (the fully static executable, TWISTFIT_SOLVER_INIT_DEFERRED).
#include <gtest/gtest.h>

#include <string>

#include "fit_examples.h"
#include "run.h"

namespace twistfit {
namespace {

using namespace twistfit::testing;  // RunBinary, kSlow

const std::string kGompSays = "OPENMP DISPLAY ENVIRONMENT BEGIN";

RunResult RunWithGompDisplay(const std::string& args) {
  return RunBinary("/usr/bin/env", std::string("OMP_DISPLAY_ENV=true '") + TWISTFIT_BINARY + "' " + args);
}

TEST(SolverStackCli, OnlyTheCommandsThatSolveRunItsInitialisers) {
#if !TWISTFIT_SOLVER_INIT_DEFERRED
  GTEST_SKIP() << "this build does not defer them (shared libraries or no static runtime: cmake/StaticDeps.cmake)";
#endif
  for (const char* args : {"--version", "help", "predict --help", "predict --mu 0.3 --G 3MPa --P 20N --a 5mm --beta 0:0.01:3"}) {
    const auto r = RunWithGompDisplay(args);
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
    EXPECT_EQ(r.err.find(kGompSays), std::string::npos) << args << " ran libgomp's initialiser: " << r.err;
  }
  const auto fit = RunWithGompDisplay("fit '" + kSlow + "' --a 5mm --json -");
  EXPECT_EQ(fit.exit_code, 0) << fit.err;
  EXPECT_NE(fit.out.find("\"status\": \"ok\""), std::string::npos) << fit.out;
  EXPECT_NE(fit.err.find(kGompSays), std::string::npos) << "fit did not run libgomp's initialiser: " << fit.err;
  const auto help = RunWithGompDisplay("help fit");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_NE(help.err.find(kGompSays), std::string::npos) << "help fit did not run libgomp's initialiser: " << help.err;
}

}  // namespace
}  // namespace twistfit
