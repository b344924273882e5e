#!/usr/bin/env bash
# The test command of the README: set-up (packages, configure, build), then the whole suite,
# then the same suite built with AddressSanitizer + UndefinedBehaviorSanitizer.
# Usage: scripts/test.sh            (both builds)
#        TWISTFIT_NO_SANITIZE=1 scripts/test.sh   (the release build only, for quick local runs)
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=$(nproc)

scripts/setup.sh build
ctest --test-dir build --output-on-failure -j"$JOBS"

if [ -z "${TWISTFIT_NO_SANITIZE:-}" ]; then
  echo "== the suite again under ASan + UBSan ==" >&2
  # With the solving commands in their own executable (TWISTFIT_SEPARATE_SOLVER, apps/twistfit/
  # CMakeLists.txt), the build's other layout: tests/cli/test_startup_cli.cc runs here.
  # The CLI tests (ctest label `cli`) only start the binary and read its output: the release
  # build's drivers run against the sanitizer build's binary (tests/twistfit_binary.h), so the
  # sanitizer build does not compile them again (TWISTFIT_CLI_TESTS=OFF).
  scripts/setup.sh build-asan -DTWISTFIT_SANITIZE=ON -DTWISTFIT_BENCH=OFF -DTWISTFIT_STUDIES=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DTWISTFIT_SEPARATE_SOLVER=ON -DTWISTFIT_CLI_TESTS=OFF
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  ctest --test-dir build-asan --output-on-failure -j"$JOBS"
  echo "== the CLI tests against the ASan + UBSan binary ==" >&2
  TWISTFIT_TEST_BINARY="$PWD/build-asan/apps/twistfit/twistfit" ctest --test-dir build -L cli --output-on-failure -j"$JOBS"
fi
