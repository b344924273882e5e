#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS] — build the reader fuzzer with clang + ASan/UBSan and run it.
#   SECONDS   total fuzzing time (default 600)
# Environment: CC/CXX (default clang-14/clang++-14), FUZZ_BUILD_DIR (default build-fuzz),
#   FUZZ_MAX_LEN (largest input, default 65536; smaller runs faster).
# Seeds: tests/fuzz/corpus/seeds (synthetic layouts and bad-input cases), the regression inputs
# in tests/fuzz/corpus/regressions, and ../shared/samples when present (read only). New corpus
# units go to $FUZZ_BUILD_DIR/fuzz-work/corpus; crashes to $FUZZ_BUILD_DIR/fuzz-work/artifacts.
# A crash input must be copied to tests/fuzz/corpus/regressions/ and fixed: test_io replays
# every committed input (FuzzCorpus.ReplayCommittedInputs).
set -euo pipefail
secs=${1:-600}
root=$(cd "$(dirname "$0")/.." && pwd)
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
cc=${CC:-clang-14}
cxx=${CXX:-clang++-14}
cmake -S "$root" -B "$build" -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTWISTFIT_FUZZ=ON -DTWISTFIT_SANITIZE=ON -DTWISTFIT_BENCH=OFF >/dev/null
cmake --build "$build" -j2 --target fuzz_reader
work="$build/fuzz-work"
mkdir -p "$work/corpus" "$work/artifacts"
dirs=("$work/corpus" "$root/tests/fuzz/corpus/seeds" "$root/tests/fuzz/corpus/regressions")
[ -d "$root/../shared/samples" ] && dirs+=("$root/../shared/samples")
echo "fuzz.sh: running fuzz_reader for ${secs}s (ASan+UBSan) on ${dirs[*]}" >&2
set +e
"$build/tests/fuzz/fuzz_reader" -max_total_time="$secs" -max_len="${FUZZ_MAX_LEN:-65536}" -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$work/artifacts/" -print_final_stats=1 "${dirs[@]}"
rc=$?
set -e
crashes=$(find "$work/artifacts" -type f | wc -l)
echo "fuzz.sh: exit $rc, $crashes artifact(s) in $work/artifacts" >&2
exit $rc
