# Start-up time (issue 14): link the static archives Debian ships for the dependencies instead
# of their shared libraries. `twistfit --version` spent most of its 11-18 ms in the kernel and
# the dynamic loader (28 shared libraries, 3061 relocations, 368 page faults); with the archives
# it loaded 6 (libc, libm, ld.so, libmetis, libunwind, liblzma) and took about 0.4x the CPU
# time. Now the executables of apps/twistfit are fully static: the one that solves takes
# libunwind's archive (ordered behind libgcc_eh, see glog below) and no libmetis (Debian ships no
# archive; apps/twistfit/no_metis.cc), a separate front (TWISTFIT_SEPARATE_SOLVER) needs none of
# the solver stack. They are
# fixed-address executables (-no-pie): a PIE of this size carries ~25000 relative relocations
# to apply, dirtying their pages, at every start.
#
# Included from the top-level CMakeLists.txt after find_package. It rewrites the imported
# targets' locations (GSL, glog, gflags, SuiteSparse, CXSparse, SQLite) and Ceres's link
# interface (LAPACK/BLAS from ATLAS), so every executable of the build (the tool, its tests and
# benchmarks) links the same way; libstdc++, libgcc and libc are linked statically into the tool
# only (apps/twistfit/CMakeLists.txt). Off under TWISTFIT_SANITIZE (ASan wants the shared runtime
# libraries) and when any archive is missing: then nothing changes and a message says why.
option(TWISTFIT_STATIC_DEPS "Link static archives of the dependencies where they exist (start-up time)" ON)
set(TWISTFIT_STATIC_DEPS_ACTIVE OFF)
set(TWISTFIT_STATIC_RUNTIME_OK OFF)  # below: the executable that solves can be linked fully static
if(NOT TWISTFIT_STATIC_DEPS OR TWISTFIT_SANITIZE)
  return()
endif()

# name -> TWISTFIT_A_<name>: the archive's path, or NOTFOUND.
set(_twistfit_archives gsl gslcblas glog gflags cholmod spqr amd camd ccolamd colamd suitesparseconfig cxsparse
    lapack f77blas cblas atlas sqlite3)
set(_missing "")
foreach(name ${_twistfit_archives})
  find_library(TWISTFIT_A_${name} NAMES lib${name}.a)
  if(NOT TWISTFIT_A_${name})
    list(APPEND _missing lib${name}.a)
  endif()
endforeach()
# The Fortran runtime and OpenMP of the ATLAS archives come with the compiler.
foreach(name gfortran quadmath gomp)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${name}.a OUTPUT_VARIABLE TWISTFIT_A_${name}
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT IS_ABSOLUTE "${TWISTFIT_A_${name}}")
    list(APPEND _missing lib${name}.a)
  endif()
endforeach()
# Optional: libunwind's and liblzma's archives and libgcc_eh, for executables with a static runtime (glog below).
find_library(TWISTFIT_A_unwind NAMES libunwind.a)
find_library(TWISTFIT_A_lzma NAMES liblzma.a)
execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libgcc_eh.a OUTPUT_VARIABLE TWISTFIT_A_gcc_eh
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT IS_ABSOLUTE "${TWISTFIT_A_gcc_eh}")
  set(TWISTFIT_A_gcc_eh "")
endif()
find_library(TWISTFIT_SO_metis NAMES metis libmetis.so.5)  # Debian: no libmetis.so symlink without libmetis-dev
find_library(TWISTFIT_SO_unwind NAMES unwind)
foreach(t GSL::gsl GSL::gslcblas glog::glog gflags SuiteSparse::CHOLMOD SuiteSparse::SPQR CXSparse::CXSparse)
  if(NOT TARGET ${t})
    list(APPEND _missing "target ${t}")
  endif()
endforeach()
if(NOT TWISTFIT_SO_metis OR NOT TWISTFIT_SO_unwind)
  list(APPEND _missing "libmetis/libunwind")
endif()
if(_missing)
  message(STATUS "twistfit: linking shared libraries (TWISTFIT_STATIC_DEPS: missing ${_missing})")
  return()
endif()

# An executable that sets the target property TWISTFIT_STATIC_RUNTIME (the one that solves) is
# linked fully static: libunwind's archive instead of its shared library (glog, below) and no
# libmetis (apps/twistfit/no_metis.cc says why that is safe).
# TWISTFIT_STATIC_RUNTIME_OK says whether the archives for that are there.
set(_static_rt "$<BOOL:$<TARGET_PROPERTY:TWISTFIT_STATIC_RUNTIME>>")
set(_metis ${TWISTFIT_SO_metis})
if(TWISTFIT_A_gcc_eh AND TWISTFIT_A_unwind AND TWISTFIT_A_lzma)
  set(TWISTFIT_STATIC_RUNTIME_OK ON)
  set(_metis "$<$<NOT:${_static_rt}>:${TWISTFIT_SO_metis}>")
endif()

# An imported target now names the archive, for every configuration.
function(_twistfit_use_archive target archive)
  set_property(TARGET ${target} PROPERTY IMPORTED_LOCATION ${archive})
  foreach(cfg RELEASE DEBUG RELWITHDEBINFO MINSIZEREL NOCONFIG)
    set_property(TARGET ${target} PROPERTY IMPORTED_LOCATION_${cfg} ${archive})
  endforeach()
  set_property(TARGET ${target} PROPERTY IMPORTED_NO_SONAME TRUE)
endfunction()

set(_blas ${TWISTFIT_A_lapack} ${TWISTFIT_A_f77blas} ${TWISTFIT_A_cblas} ${TWISTFIT_A_atlas} ${TWISTFIT_A_gfortran}
    ${TWISTFIT_A_quadmath} ${TWISTFIT_A_gomp} Threads::Threads m)
_twistfit_use_archive(GSL::gsl ${TWISTFIT_A_gsl})
_twistfit_use_archive(GSL::gslcblas ${TWISTFIT_A_gslcblas})
if(TARGET SQLite::SQLite3)  # the batch layer (TWISTFIT_WITH_BATCH)
  _twistfit_use_archive(SQLite::SQLite3 ${TWISTFIT_A_sqlite3})
  set_property(TARGET SQLite::SQLite3 APPEND PROPERTY INTERFACE_LINK_LIBRARIES Threads::Threads ${CMAKE_DL_LIBS} m)
endif()
_twistfit_use_archive(gflags ${TWISTFIT_A_gflags})
set_property(TARGET gflags PROPERTY INTERFACE_LINK_LIBRARIES Threads::Threads)
_twistfit_use_archive(glog::glog ${TWISTFIT_A_glog})
# glog's stack traces use libunwind. Its archive also defines the C++ unwinder's _Unwind_*
# (Resume.o), which clash with libgcc_eh's: a TWISTFIT_STATIC_RUNTIME executable gets
# libgcc_eh.a ahead of libunwind.a, so _Unwind_* come from libgcc_eh and only libunwind's own
# unw_* objects (and liblzma.a, for its compressed debug info) are pulled in. Everything else
# (tests and benchmarks with the shared libgcc_s, where a second unwinder must not be linked)
# keeps libunwind.so.
set(_unwind_so ${TWISTFIT_SO_unwind})
if(TWISTFIT_STATIC_RUNTIME_OK)
  set(_unwind_so "$<$<NOT:${_static_rt}>:${TWISTFIT_SO_unwind}>" "$<${_static_rt}:${TWISTFIT_A_gcc_eh}>"
      "$<${_static_rt}:${TWISTFIT_A_unwind}>" "$<${_static_rt}:${TWISTFIT_A_lzma}>")
endif()
set_property(TARGET glog::glog PROPERTY INTERFACE_LINK_LIBRARIES gflags ${_unwind_so})
_twistfit_use_archive(SuiteSparse::CHOLMOD ${TWISTFIT_A_cholmod})
set_property(TARGET SuiteSparse::CHOLMOD PROPERTY INTERFACE_LINK_LIBRARIES
             ${TWISTFIT_A_amd} ${TWISTFIT_A_camd} ${TWISTFIT_A_ccolamd} ${TWISTFIT_A_colamd}
             ${TWISTFIT_A_suitesparseconfig} ${_metis} ${_blas})
_twistfit_use_archive(SuiteSparse::SPQR ${TWISTFIT_A_spqr})
set_property(TARGET SuiteSparse::SPQR PROPERTY INTERFACE_LINK_LIBRARIES SuiteSparse::CHOLMOD ${_blas})
_twistfit_use_archive(CXSparse::CXSparse ${TWISTFIT_A_cxsparse})
# Ceres's own interface names the shared LAPACK/BLAS files: the ATLAS archives instead.
get_target_property(_ceres_libs Ceres::ceres INTERFACE_LINK_LIBRARIES)
list(FILTER _ceres_libs EXCLUDE REGEX "/lib(lapack|blas|f77blas|atlas)\\.so$")
list(APPEND _ceres_libs ${_blas})
set_property(TARGET Ceres::ceres PROPERTY INTERFACE_LINK_LIBRARIES "${_ceres_libs}")
# OpenSSL's libcrypto (SHA-256 of the batch layer): 4.7 MB of shared library and ~3000 symbol
# relocations at every start, for one hash function. Its archive when Debian ships it (libssl-dev).
find_library(TWISTFIT_A_crypto NAMES libcrypto.a)
set(_crypto "")
if(TARGET OpenSSL::Crypto AND TWISTFIT_A_crypto)
  _twistfit_use_archive(OpenSSL::Crypto ${TWISTFIT_A_crypto})
  set_property(TARGET OpenSSL::Crypto PROPERTY INTERFACE_LINK_LIBRARIES Threads::Threads ${CMAKE_DL_LIBS})
  set(_crypto ", OpenSSL's libcrypto")
endif()
set(TWISTFIT_STATIC_DEPS_ACTIVE ON)
message(STATUS "twistfit: linking the static archives of GSL, glog, gflags, SuiteSparse, ATLAS, SQLite${_crypto}")
