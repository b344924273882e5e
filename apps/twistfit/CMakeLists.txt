# The CLI: main.cc wires one file per subcommand (cmd_*.cc); all logic lives in the libraries.
# A subcommand's file is built only when its layer is (cmd_inspect/convert need io, cmd_fit fit).
#
# With TWISTFIT_SEPARATE_SOLVER (below), two executables from the same main.cc and command table
# (start-up, issue 14; commands.h):
# - twistfit, the one on PATH: predict, inspect, convert, dem, help and --version, without the
#   solver stack (Ceres, glog, gflags, SuiteSparse, ATLAS, libgomp, SQLite, OpenSSL), linked fully
#   static when the dependencies' archives are (cmake/StaticDeps.cmake): no dynamic loader, no
#   shared library, no static initialiser of those libraries at start;
# - twistfit-solver: every command (the solving ones are fit, slip, batch, merge); twistfit execs
#   it for those. Beside twistfit in the build tree, in libexec/twistfit when installed.
# By default twistfit is one executable with every command, fully static as well.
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

# Where the solving commands live: in twistfit itself (the default: one executable), or in
# twistfit-solver, which a small twistfit execs for them. Paired runs at load 12 (README, "Speed of
# the program around the model"): separate, `--version` 3.4 ms and a small `fit` 21.5 ms; one
# executable, 5.0 and 16.8 ms (the second exec costs 2-4 ms on this VM). Small fits are what
# start-up matters for, so one executable; scripts/test.sh builds the other way under ASan, so
# that both stay tested.
option(TWISTFIT_SEPARATE_SOLVER "fit, slip, batch and merge in twistfit-solver, exec'ed by twistfit" OFF)
add_executable(twistfit main.cc)
target_link_libraries(twistfit PRIVATE twistfit_cli twistfit_warnings)
target_compile_definitions(twistfit PRIVATE ${_layers})
install(TARGETS twistfit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(_solving "")  # the executable that solves, if any
if(TWISTFIT_SOLVING_SOURCES)
  set(_solving twistfit)
  if(TWISTFIT_SEPARATE_SOLVER)
    set(_solving twistfit-solver)
    add_executable(twistfit-solver main.cc)
    target_link_libraries(twistfit-solver PRIVATE twistfit_cli twistfit_warnings)
    target_compile_definitions(twistfit-solver PRIVATE ${_layers})
    # Building twistfit builds what it execs: the tests run the front.
    add_dependencies(twistfit twistfit-solver)
    install(TARGETS twistfit-solver RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/twistfit)
  endif()
  target_sources(${_solving} PRIVATE read_tests.cc ${TWISTFIT_SOLVING_SOURCES} fit_report.cc fit_plot.cc)
  target_link_libraries(${_solving} PRIVATE twistfit::analysis)
  target_compile_definitions(${_solving} PRIVATE TWISTFIT_SOLVER_EXE)
  if(TARGET twistfit::batch)
    target_link_libraries(${_solving} PRIVATE twistfit::batch)
    target_sources(${_solving} PRIVATE batch_report.cc batch_plot.cc)
  endif()
endif()

# Start-up (issue 14, cmake/StaticDeps.cmake): with the dependencies' static archives, every
# executable here is static (the kernel maps them and jumps in: no dynamic loader, no relocations; the
# PIE had 25374 relative ones, 305 page faults of `--version` against 170). The solving one links
# libunwind's archive and no METIS (no_metis.cc); dynamic, the solver spent 2.5 ms more per start
# loading libc, libm, libmetis, libunwind and liblzma. Both also drop the archives' unreferenced
# sections and keep code and read-only data in one segment (fewer mappings, fewer page faults:
# fault-around does not cross one): the solver's `--version` 107 -> 87 page faults, 5.35 -> 4.63
# ms; the front 59 -> 53 (load 13, paired).
if(TWISTFIT_STATIC_DEPS_ACTIVE)
  target_link_options(twistfit PRIVATE -Wl,--gc-sections -Wl,-z,noseparate-code -no-pie)
  if(TARGET twistfit-solver)
    target_link_options(twistfit-solver PRIVATE -Wl,--gc-sections -Wl,-z,noseparate-code -no-pie)
  endif()
  if(NOT _solving)
    target_link_options(twistfit PRIVATE -static)
  elseif(NOT TWISTFIT_STATIC_RUNTIME_OK)  # no libunwind.a/liblzma.a: libmetis and libunwind.so stay
    target_link_options(${_solving} PRIVATE -static-libstdc++ -static-libgcc)
    if(TARGET twistfit-solver)
      target_link_options(twistfit PRIVATE -static)
    endif()
  else()
    target_link_options(twistfit PRIVATE -static)
    if(TARGET twistfit-solver)
      target_link_options(twistfit-solver PRIVATE -static)
    endif()
    target_sources(${_solving} PRIVATE no_metis.cc)
    # glog and gflags come as -Wl,-Bstatic -lNAME -Wl,-Bdynamic: end the line static, so that the
    # compiler's own libraries (libstdc++, libm, libc) are the archives too.
    set_property(TARGET ${_solving} PROPERTY LINK_SEARCH_END_STATIC ON)
    set_property(TARGET ${_solving} PROPERTY TWISTFIT_STATIC_RUNTIME ON)  # libunwind.a, no libmetis (StaticDeps.cmake)
  endif()
endif()

# Unity build of the apps (CI time): CLI11 2.1 is header-only and its namespace-scope validator
# objects are code generated in every translation unit that includes it (8 s of CPU each in the
# release build, 16 s under the sanitizers, for 12 of the apps' files). One TU per target makes it
# once; no two apps files may define the same name at namespace scope (anonymous ones included).
foreach(_t twistfit_cli twistfit twistfit-solver)
  if(TARGET ${_t})
    set_target_properties(${_t} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
endforeach()
