include(GoogleTest)
# ../shared beside the checkout holds the vendor samples, NIST files and the 25-digit master
# table; tests that need it FAIL with a message naming what is missing (tests/shared_data.h:
# TWISTFIT_ALLOW_MISSING_SHARED=1 makes them skip instead, except under CI).
set(TWISTFIT_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The project's shared folder")

# One precompiled header for every test target (gtest, nlohmann/json and the standard headers the
# tests use most): parsing them was ~3 s of CPU in each of ~47 test translation units, twice in
# scripts/test.sh (release and sanitizer builds). Built once on this anchor target with the same
# flags as the tests (-O1, the same definitions), reused by each test through REUSE_FROM.
add_library(twistfit_test_pch OBJECT pch_anchor.cc)
target_link_libraries(twistfit_test_pch PRIVATE GTest::gtest nlohmann_json::nlohmann_json twistfit_warnings twistfit_flags)
target_compile_options(twistfit_test_pch PRIVATE -O1)
set_target_properties(twistfit_test_pch PROPERTIES TWISTFIT_TEST_CODE ON)  # -O0 under the sanitizers (../CMakeLists.txt)
target_compile_definitions(twistfit_test_pch PRIVATE
  TWISTFIT_SHARED_DIR="${TWISTFIT_SHARED_DIR}"
  TWISTFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TWISTFIT_BINARY="$<TARGET_FILE:twistfit>")
target_precompile_headers(twistfit_test_pch PRIVATE
  <gtest/gtest.h> <nlohmann/json.hpp>
  <algorithm> <cmath> <cstdio> <cstdlib> <filesystem> <fstream> <map> <numbers> <random>
  <sstream> <string> <vector>)

# CLI tests (the flag CLI of twistfit_add_test) only start the built binary and read what it writes:
# they carry the ctest label `cli` and find the binary through tests/twistfit_binary.h. The
# sanitizer build of scripts/test.sh turns them off (TWISTFIT_CLI_TESTS=OFF) and runs the release
# build's ones against its own binary instead (TWISTFIT_TEST_BINARY), which saves compiling and
# linking ~20 test drivers a second time; every test still runs against the instrumented binary.
option(TWISTFIT_CLI_TESTS "Build the tests that drive the twistfit binary" ON)

# twistfit_add_test(NAME [CLI] SOURCES... LIBS lib...)
function(twistfit_add_test name)
  cmake_parse_arguments(T "CLI" "" "SOURCES;LIBS" ${ARGN})
  if(T_CLI AND NOT TWISTFIT_CLI_TESTS)
    return()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main twistfit_warnings twistfit_flags)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  # Test code itself is compiled at -O1 (after the build type's -O3, so it wins): gtest's macro
  # expansions are where the build spends its time, not where the tests do (the libraries under
  # test keep the build's flags). Measured: test_slip_cli.cc 8.6 s -> 6.7 s of CPU.
  target_compile_options(${name} PRIVATE -O1)
  set_target_properties(${name} PROPERTIES TWISTFIT_TEST_CODE ON)
  target_precompile_headers(${name} REUSE_FROM twistfit_test_pch)
  target_compile_definitions(${name} PRIVATE
    TWISTFIT_SHARED_DIR="${TWISTFIT_SHARED_DIR}"
    TWISTFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TWISTFIT_BINARY="$<TARGET_FILE:twistfit>")
  if(T_CLI)
    add_dependencies(${name} twistfit)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS cli)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endfunction()

foreach(d common model io fit analysis batch cli dem)
  if((d STREQUAL "io" AND NOT TARGET twistfit::io) OR (d STREQUAL "fit" AND NOT TARGET twistfit::fit)
     OR (d STREQUAL "analysis" AND NOT TARGET twistfit::analysis) OR (d STREQUAL "batch" AND NOT TARGET twistfit::batch))
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()

# The Python route's failures (scripts/python_route.py, issue 13), pinned: the literal route's
# limit x = 3.86 with a clear error, the naive table's K = inf below kp = 1e-154 refused, and both
# routes against the 25-digit table where they work. Needs python3 with scipy and lmfit (setup.sh).
find_program(TWISTFIT_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(TWISTFIT_PYTHON3 NAMES python3)
add_test(NAME python_route_self_test COMMAND ${TWISTFIT_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/python_route.py self-test)
set_tests_properties(python_route_self_test PROPERTIES TIMEOUT 120
                     ENVIRONMENT "TWISTFIT_SHARED_DIR=${TWISTFIT_SHARED_DIR}")
