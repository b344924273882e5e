// twistfit/fit/solver_log.h — keeps the solver stack's own log lines (glog, through Ceres) off
// stderr. Header only, and without <glog/logging.h>: the CLI's start-up avoids glog's headers and
// initialisers in the commands that do not solve (apps/twistfit/solver_stack.h).
//
// Contract: QuietSolverLog() sets glog's minimum level to FATAL, so only an abort is printed.
// Why: Ceres logs some terminations with LOG(ERROR) whatever Solver::Options::logging_type says
// (trust_region_minimizer.cc: "Terminating: Residual and Jacobian evaluation failed", when the
// model refuses a trial point, which the fit handles and reports in its own status), and glog
// writes a timestamped line and "Logging before InitGoogleLogging()" to stderr: noise a person
// cannot act on, different in every run. Call it after glog's static initialisers ran (its flag
// is one of them): at the start of main, or after the CLI's deferred initialisers. Not
// thread-safe against a solve running at the same time.
#pragma once

#include <cstdint>

// glog's minimum log level, as <glog/logging.h> declares it (gflags' DECLARE_int32).
namespace fLI {
extern std::int32_t FLAGS_minloglevel;
}

namespace twistfit::fit {

inline void QuietSolverLog() { fLI::FLAGS_minloglevel = 3; }  // google::GLOG_FATAL

}  // namespace twistfit::fit
