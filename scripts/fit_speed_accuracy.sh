#!/usr/bin/env bash
# fit_speed_accuracy.sh — every number and chart of issue 13 (README "Speed against accuracy of
# whole fits"): the fit-method study, twistfit against the Python route (SciPy + lmfit) on the
# same files, and many files through `twistfit batch` against one Python loop.
#
# Usage: scripts/fit_speed_accuracy.sh [BUILD_DIR]
#   BUILD_DIR defaults to build (Release); twistfit and twistfit_fit_methods are (re)built unless
#   SKIP_BUILD=1. Environment: REPLICATES (fit-method study, default 12), THREADS (0 = all cores),
#   RUN (scratch directory for the generated files, default BUILD_DIR/fit_speed_accuracy).
# Writes data/figures/fit_methods.{csv,md,png} and data/figures/python_route.{md,png}.
# Takes a few minutes on 2 loaded cores (the literal Python route is most of it).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
figs="$root/data/figures"
run="${RUN:-$build/fit_speed_accuracy}"
py=/usr/bin/python3
[[ -x $py ]] || py=python3

if [[ "${SKIP_BUILD:-0}" != 1 ]]; then
  [[ -f "$build/CMakeCache.txt" ]] || cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$build" -j"${JOBS:-2}" --target twistfit twistfit_fit_methods
fi
tw="$build/apps/twistfit/twistfit"
study="$build/apps/studies/twistfit_fit_methods"
for exe in "$tw" "$study"; do [[ -x "$exe" ]] || { echo "fit_speed_accuracy.sh: $exe not built" >&2; exit 1; }; done
rm -rf "$run"
mkdir -p "$run" "$figs"

rev="$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
machine="$(nproc) vCPU $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(c++ --version | head -1)"
load0="$(cut -d' ' -f1-3 /proc/loadavg)"

echo "== 1/3 fit methods (twistfit_fit_methods)" >&2
"$study" --replicates "${REPLICATES:-12}" --threads "${THREADS:-0}" --csv "$figs/fit_methods.csv" > "$run/fit_methods.md"

echo "== 2/3 the Python route on the same files" >&2
"$py" "$root/scripts/python_route.py" make-files "$run" "$tw"
"$py" "$root/scripts/python_route.py" compare "$run" "$tw" > "$run/python_route.json"

echo "== 3/3 many files: twistfit batch against one Python loop" >&2
now() { date +%s.%N; }
sub() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", a - b }'; }
{
  echo "["
  sep=""
  for count in 200 1000; do
    dir="$run/batch$count"
    t0=$(now); "$tw" batch "$dir" --out "$run/out${count}_1" --a 5mm --jobs 1 --no-plots > /dev/null 2>&1 || true; t1=$(now)
    "$tw" batch "$dir" --out "$run/out${count}_2" --a 5mm --jobs 2 --no-plots > /dev/null 2>&1 || true; t2=$(now)
    pyjson="$("$py" "$root/scripts/python_route.py" loop "$dir" --route tabulated)"
    t3=$(now)
    printf '%s{"files": %d, "twistfit_jobs1_s": %s, "twistfit_jobs2_s": %s, "python_s": %s, "python": %s}\n' \
      "$sep" "$count" "$(sub "$t1" "$t0")" "$(sub "$t2" "$t1")" "$(sub "$t3" "$t2")" "$pyjson"
    sep=","
    echo "   $count files done" >&2
  done
  echo "]"
} > "$run/batch.json"

load1="$(cut -d' ' -f1-3 /proc/loadavg)"
echo "$machine, load average $load0 at the start and $load1 at the end (shared with other jobs), library commit $rev, $(date -u +%Y-%m-%dT%H:%MZ)" > "$run/machine.txt"
{
  cat "$run/fit_methods.md"
  echo
  echo "Machine: $(cat "$run/machine.txt")."
} > "$figs/fit_methods.md"
"$py" "$root/scripts/fit_speed_accuracy_report.py" "$figs" "$run"
echo "wrote $figs/fit_methods.{csv,md,png} and $figs/python_route.{md,png}" >&2
