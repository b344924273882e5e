# The CLI: main.cc wires one file per subcommand (cmd_*.cc); all logic lives in the libraries.
# A subcommand's file is built only when its layer is (cmd_inspect/convert need io, cmd_fit fit).
#
# Two executables from the same main.cc and command table (start-up, issue 14; commands.h):
# - twistfit, the one on PATH: predict, inspect, convert, dem, help and --version, without the
#   solver stack (Ceres, glog, gflags, SuiteSparse, ATLAS, libgomp, SQLite, OpenSSL), linked fully
#   static when the dependencies' archives are (cmake/StaticDeps.cmake): no dynamic loader, no
#   shared library, no static initialiser of those libraries at start;
# - twistfit-solver: every command (the solving ones are fit, slip, batch, merge); twistfit execs
#   it for those. Beside twistfit in the build tree, in libexec/twistfit when installed.
include(GNUInstallDirs)
file(GLOB TWISTFIT_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc)
if(NOT TARGET twistfit::io)
  list(FILTER TWISTFIT_CMD_SOURCES EXCLUDE REGEX "cmd_(inspect|convert|fit|slip)\\.cc$")
endif()
if(NOT TARGET twistfit::analysis)
  list(FILTER TWISTFIT_CMD_SOURCES EXCLUDE REGEX "cmd_(fit|slip)\\.cc$")
endif()
if(NOT TARGET twistfit::batch)
  list(FILTER TWISTFIT_CMD_SOURCES EXCLUDE REGEX "cmd_(batch|merge)\\.cc$")
endif()
set(TWISTFIT_SOLVING_SOURCES ${TWISTFIT_CMD_SOURCES})
list(FILTER TWISTFIT_SOLVING_SOURCES INCLUDE REGEX "cmd_(fit|slip|batch|merge)\\.cc$")
list(FILTER TWISTFIT_CMD_SOURCES EXCLUDE REGEX "cmd_(fit|slip|batch|merge)\\.cc$")

# What both executables share, compiled once: the dispatcher and the commands that do not solve.
add_library(twistfit_cli OBJECT dispatch.cc cli_common.cc gnuplot.cc ${TWISTFIT_CMD_SOURCES})
target_link_libraries(twistfit_cli PUBLIC twistfit::model twistfit::dem CLI11::CLI11 nlohmann_json::nlohmann_json
                      PRIVATE twistfit_warnings)
if(TARGET twistfit::io)
  target_sources(twistfit_cli PRIVATE read_options.cc)
  target_link_libraries(twistfit_cli PUBLIC twistfit::io)
endif()
file(RELATIVE_PATH _solver_from_bindir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBEXECDIR}/twistfit)
target_compile_definitions(twistfit_cli PUBLIC TWISTFIT_VERSION="${PROJECT_VERSION}"
                           PRIVATE TWISTFIT_SOLVER_NAME="twistfit-solver" TWISTFIT_SOLVER_FROM_BINDIR="${_solver_from_bindir}")

# The rows of main.cc's table: every layer that is built (the front leaves the solving rows' setup out).
set(_layers "")
foreach(lib io fit analysis batch)
  if(TARGET twistfit::${lib})
    string(TOUPPER ${lib} LIB)
    list(APPEND _layers TWISTFIT_HAVE_${LIB})
  endif()
endforeach()

add_executable(twistfit main.cc)
target_link_libraries(twistfit PRIVATE twistfit_cli twistfit_warnings)
target_compile_definitions(twistfit PRIVATE ${_layers})
install(TARGETS twistfit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(TWISTFIT_SOLVING_SOURCES)
  add_executable(twistfit-solver main.cc read_tests.cc ${TWISTFIT_SOLVING_SOURCES})
  target_link_libraries(twistfit-solver PRIVATE twistfit_cli twistfit::analysis twistfit_warnings)
  target_compile_definitions(twistfit-solver PRIVATE ${_layers} TWISTFIT_SOLVER_EXE)
  target_sources(twistfit-solver PRIVATE fit_report.cc fit_plot.cc)
  if(TARGET twistfit::batch)
    target_link_libraries(twistfit-solver PRIVATE twistfit::batch)
    target_sources(twistfit-solver PRIVATE batch_report.cc batch_plot.cc)
  endif()
  # Building twistfit builds what it execs: the tests run the front.
  add_dependencies(twistfit twistfit-solver)
  install(TARGETS twistfit-solver RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/twistfit)
endif()

# Start-up (issue 14, cmake/StaticDeps.cmake): with the dependencies' static archives, the front
# is one static executable (the kernel maps it and jumps to it), and the solver carries the C++
# runtime and libunwind, leaving the dynamic loader libc, libm and libmetis (no archive in Debian). Neither is position-independent, so the loader has no relative
# relocations to apply (25374 of them in the PIE: 305 page faults of `--version` against 170).
# Both also drop the archives' unreferenced sections and keep code and read-only data in one
# segment (fewer mappings, fewer page faults: fault-around does not cross one): the solver's
# `--version` 107 -> 87 page faults, 5.35 -> 4.63 ms; the front 59 -> 53 (load 13, paired).
if(TWISTFIT_STATIC_DEPS_ACTIVE)
  foreach(t twistfit twistfit-solver)
    if(TARGET ${t})
      target_link_options(${t} PRIVATE -Wl,--gc-sections -Wl,-z,noseparate-code)
    endif()
  endforeach()
  target_link_options(twistfit PRIVATE -static -no-pie)
  if(TARGET twistfit-solver AND NOT TWISTFIT_STATIC_RUNTIME_OK)  # no libunwind.a/liblzma.a: as before
    target_link_options(twistfit-solver PRIVATE -static-libstdc++ -static-libgcc -no-pie)
  elseif(TARGET twistfit-solver)
    target_link_options(twistfit-solver PRIVATE -static -no-pie)
    target_sources(twistfit-solver PRIVATE no_metis.cc)
    # glog and gflags come as -Wl,-Bstatic -lNAME -Wl,-Bdynamic: end the line static, so that the
    # compiler's own libraries (libstdc++, libm, libc) are the archives too.
    set_property(TARGET twistfit-solver PROPERTY LINK_SEARCH_END_STATIC ON)
    set_property(TARGET twistfit-solver PROPERTY TWISTFIT_STATIC_RUNTIME ON)  # libunwind.a, no libmetis (StaticDeps.cmake)
  endif()
endif()
