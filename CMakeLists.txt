cmake_minimum_required(VERSION 3.20)
project(twistfit VERSION 0.1.0 LANGUAGES C CXX)

# Options. The default build is portable x86-64: no -march=native (see docs in README).
option(TWISTFIT_NATIVE "Compile for the build machine's instruction set (-march=native)" OFF)
option(TWISTFIT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(TWISTFIT_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(TWISTFIT_BENCH "Build the Google Benchmark targets" ON)
option(TWISTFIT_STUDIES "Build the study programs of apps/studies (stability map, coverage, ...)" ON)
include(CTest)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_package(Ceres REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(Threads REQUIRED)
# Shortest round-trip number output (common/format.cc), header-only: Debian libfmt-dev.
find_package(fmt REQUIRED)
# The batch layer's results store (Debian libsqlite3-dev).
option(TWISTFIT_WITH_BATCH "Build the batch layer (batch, merge; needs SQLite)" ON)
if(TWISTFIT_WITH_BATCH)
  find_package(SQLite3 REQUIRED)
  find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of the content key (Debian libssl-dev)
endif()

# Static archives of the dependencies where Debian ships them (start-up time; issue 14).
include(cmake/StaticDeps.cmake)

# One interface target carries the warning flags and build-wide options.
add_library(twistfit_warnings INTERFACE)
target_compile_options(twistfit_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# GCC 12 reports false -Wrestrict positives inside std::string (GCC bug 105651).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(twistfit_warnings INTERFACE -Wno-restrict)
endif()
add_library(twistfit_flags INTERFACE)
# -fno-math-errno lets GCC vectorise loops that call sqrt; errno is never read here.
target_compile_options(twistfit_flags INTERFACE -fno-math-errno)
if(TWISTFIT_NATIVE)
  target_compile_options(twistfit_flags INTERFACE -march=native)
endif()
if(TWISTFIT_SANITIZE)
  # The code under test (libraries and apps): AddressSanitizer + UndefinedBehaviorSanitizer at -O1
  # -g1 (after the build type's flags, so they win): the level ASan recommends, line tables for
  # its reports. -O2 -g doubled the sanitizer build's compile time (fit/solve.cc: 173 s against
  # 81 s of CPU), which is most of what CI spends.
  # The test code itself (targets with the property TWISTFIT_TEST_CODE: tests/CMakeLists.txt):
  # AddressSanitizer only, at -O0. Its memory errors are still caught; UBSan's checks belong in the
  # code under test, and gtest's expanded assertions are not where the tests spend their time.
  # Measured on tests/batch/test_batch_cli.cc: 21.5 s of CPU -> 8.6 s.
  set(_test_code "$<BOOL:$<TARGET_PROPERTY:TWISTFIT_TEST_CODE>>")
  target_compile_options(twistfit_flags INTERFACE
    $<IF:${_test_code},-fsanitize=address,-fsanitize=address$<COMMA>undefined>
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined
    $<IF:${_test_code},-O0,-O1> -g1)
  target_link_options(twistfit_flags INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(src)
add_subdirectory(apps)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(TWISTFIT_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
