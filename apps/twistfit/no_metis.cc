// METIS's two entry points that CHOLMOD's partition module calls (cholmod_metis.o), for the fully
// static executable that solves (start-up, issue 14; apps/twistfit/CMakeLists.txt): Debian ships METIS
// only as a shared library, and loading it alone kept the dynamic loader in the process (-2.5
// ms of `--version` without it, at load 11). twistfit never reaches them: its fits use Ceres's
// dense solvers only (fit/solve.cc: DENSE_QR or DENSE_NORMAL_CHOLESKY; covariance by its own
// SVD, never ceres::Covariance), and CHOLMOD orders matrices only for Ceres's sparse solvers. A
// call is a bug, so it stops the program with a message instead of returning an ordering.
#include <cstdio>
#include <cstdlib>

namespace {

[[noreturn]] void Absent(const char* function) {
  std::fprintf(stderr, "twistfit: internal error: %s called, but METIS is not linked (no static library in "
                       "Debian; twistfit's fits use dense solvers only). Please report this.\n", function);
  std::abort();
}

}  // namespace

// The arguments (METIS 5 idx_t pointers) are never read.
extern "C" int METIS_NodeND(void*, void*, void*, void*, void*, void*, void*) { Absent("METIS_NodeND"); }
extern "C" int METIS_ComputeVertexSeparator(void*, void*, void*, void*, void*, void*, void*) {
  Absent("METIS_ComputeVertexSeparator");
}
