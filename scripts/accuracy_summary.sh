#!/usr/bin/env bash
# accuracy_summary.sh — max/RMS error (in eps) of every master-curve evaluator over the committed
# mpmath table data/reference/master_curve_mp.csv, as JSON (the accuracy axis of the
# speed/accuracy chart). Replaces the former AccuracySummary.WriteJson test, which always
# skipped under ctest. The budgets themselves are asserted by tests/model/test_master_accuracy.
#
# Usage: scripts/accuracy_summary.sh [OUT.json] [BUILD_DIR]
#   OUT.json defaults to stdout; BUILD_DIR defaults to build (configured Release if needed).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-}"
build="${2:-$root/build}"
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >&2
fi
cmake --build "$build" -j"${JOBS:-2}" --target accuracy_summary >&2
if [[ -n "$out" ]]; then
  "$build/tests/model/accuracy_summary" "$out"
else
  "$build/tests/model/accuracy_summary"
fi
