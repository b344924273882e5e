// twistfit — contact parameters of fruit from rotational rheometer logs.
// Thin main: the table of commands; dispatch.cc parses, runs one and maps errors to exit codes
// (../shared/docs/cli.md): 0 success, 1 the job ran but some of it failed, 2 bad usage or unreadable input.
#include "command_table.h"
#include "dispatch.h"
#include "solver_stack.h"
#include "twistfit/common/heap.h"

namespace {

using twistfit::cli::Command;

// A command that solves: its setup where the solver stack is linked (twistfit by default, or
// twistfit-solver), after the solver stack's deferred static initialisers (solver_stack.h);
// nullptr (exec the solver) in a separate front executable (command_table.h;
// apps/twistfit/CMakeLists.txt, TWISTFIT_SEPARATE_SOLVER).
#ifdef TWISTFIT_SOLVER_EXE
#define TWISTFIT_SOLVES(setup) twistfit::cli::WithSolverStack<setup>
#else
#define TWISTFIT_SOLVES(setup) nullptr
#endif

// One row per command, in the order `twistfit help` lists them. A command whose layer is not
// built (CMake options TWISTFIT_WITH_IO / TWISTFIT_WITH_FIT) is left out. The same table is
// compiled into both executables.
constexpr Command kCommands[] = {
    {"predict", "torque against twist from the model, on a grid of angles (CSV)", twistfit::cli::SetupPredict},
#ifdef TWISTFIT_HAVE_IO
    {"inspect", "what the reader sees in rheometer exports: format, metadata, steps, channels, units",
     twistfit::cli::SetupInspect},
    {"convert", "a tidy SI table (CSV) of any supported export", twistfit::cli::SetupConvert},
#endif
#ifdef TWISTFIT_HAVE_ANALYSIS
    {"fit", "fit mu, G, eta and a to torque-twist data, with confidence intervals", TWISTFIT_SOLVES(twistfit::cli::SetupFit)},
    {"slip", "friction coefficient from the full-slip torque", TWISTFIT_SOLVES(twistfit::cli::SetupSlip)},
#endif
#ifdef TWISTFIT_HAVE_BATCH
    {"batch", "fit many samples (a manifest or a directory) into a results store, with group statistics",
     TWISTFIT_SOLVES(twistfit::cli::SetupBatch)},
    {"merge", "combine the shard outputs of one batch (--shard K/N) into one directory", TWISTFIT_SOLVES(twistfit::cli::SetupMerge)},
#endif
    {"dem", "contact parameters for a DEM code (LAMMPS, LIGGGHTS, Yade, EDEM), with each twisting law's error",
     twistfit::cli::SetupDem},
};

#ifndef TWISTFIT_SOLVER_EXE
// The front hands a solving command to the solver before its own C++ static initialisers
// (iostream and locale, CLI11's validators: ~35 of its ~60 page faults), which the solver runs
// again anyway. Priority 101 runs ahead of every default-priority initialiser; glibc passes
// argc and argv to the functions of .init_array. The table is constant-initialised.
__attribute__((constructor(101))) void ExecSolverFirst(int argc, char** argv, char** /*envp*/) {
  twistfit::cli::ExecSolverIfElsewhere(kCommands, argc, argv);
}
#endif

}  // namespace

int main(int argc, char** argv) {
  twistfit::KeepFreedMemory();  // heap.h: a fit's working set would otherwise be refaulted per fit
  return twistfit::cli::RunCommandLine(kCommands, argc, argv);
}
