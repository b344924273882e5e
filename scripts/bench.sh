#!/usr/bin/env bash
# Builds the Google Benchmark programs (portable Release build in build-bench) and runs them:
# median CPU time of REPS repetitions per case, as a table on stdout, and the full JSON of each
# program under out/bench/ (name.json). Benchmarks are not tests: nothing here passes or fails.
# Usage: scripts/bench.sh [FILTER_REGEX]      (REPS=9 by default; e.g. REPS=15 scripts/bench.sh fit)
#        scripts/bench.sh goals              the goal table of issue 14 (scripts/bench_goals.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = goals ]; then exec scripts/bench_goals.sh; fi
REPS=${REPS:-9}
FILTER=${1:-.}
scripts/setup.sh build-bench -DTWISTFIT_BENCH=ON -DCMAKE_BUILD_TYPE=Release >&2
mkdir -p out/bench
for exe in build-bench/bench/bench_*; do
  [ -x "$exe" ] || continue
  name=$(basename "$exe")
  echo "== $name ($(nproc) CPUs, load $(cut -d' ' -f1 /proc/loadavg)) ==" >&2
  "$exe" --benchmark_filter="$FILTER" --benchmark_repetitions="$REPS" \
    --benchmark_report_aggregates_only=true --benchmark_out="out/bench/$name.json" \
    --benchmark_out_format=json 2>/dev/null | awk '/_median/ { sub(/_median$/, "", $1); printf "  %-48s %12s %s\n", $1, $4, $5 }'
done
