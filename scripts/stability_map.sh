#!/usr/bin/env bash
# stability_map.sh — the stability map of the torsion fit (issue 8): builds
# twistfit_stability_map (apps/studies), runs it, writes the markdown table to
# data/figures/stability_map.md and the heatmap to data/figures/stability_map.png
# (scripts/plot_stability_map.py; python3-matplotlib). The README shows both.
#
# Usage: scripts/stability_map.sh [BUILD_DIR]
#   BUILD_DIR defaults to build-study; it is configured (Release, no tests) when it has no
#   CMakeCache.txt, and the target is (re)built unless SKIP_BUILD=1.
# Environment: REPLICATES per cell (default 60), CLEAN_REPLICATES for the four clean cells
#   (default 500: coverage to +-1 %), SEED (20261215), THREADS (0 = all cores),
#   OUT (data/figures/stability_map.md), PNG (data/figures/stability_map.png).
# Takes about a minute on 2 loaded cores (progress on stderr); the report does not depend on
# THREADS.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build-study}"
out="${OUT:-$root/data/figures/stability_map.md}"
png="${PNG:-$root/data/figures/stability_map.png}"

rev="$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
dirty="$(git -C "$root" status --porcelain --untracked-files=no -- src 2>/dev/null | awk '{print $2}' | tr '\n' ' ' | sed 's/ $//')"
if [[ "${SKIP_BUILD:-0}" != 1 ]]; then
  if [[ ! -f "$build/CMakeCache.txt" ]]; then
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF
  fi
  cmake --build "$build" -j"${JOBS:-2}" --target twistfit_stability_map
fi
exe="$build/apps/studies/twistfit_stability_map"
[[ -x "$exe" ]] || { echo "stability_map.sh: $exe not built" >&2; exit 1; }

mkdir -p "$(dirname "$out")" "$(dirname "$png")"
tmp="$(mktemp "${out}.XXXXXX")"
csv="$(mktemp /tmp/stability_map.XXXXXX.csv)"
trap 'rm -f "$tmp" "$csv"' EXIT
start=$(date +%s)
{
  "$exe" --replicates "${REPLICATES:-60}" --clean-replicates "${CLEAN_REPLICATES:-500}" --seed "${SEED:-20261215}" \
    --threads "${THREADS:-0}" --csv "$csv"
  echo
  echo "Library: commit $rev${dirty:+, with uncommitted changes in $dirty}; $(uname -m), $(c++ --version | head -1); run $(date -u +%Y-%m-%dT%H:%MZ)."
} > "$tmp"
"${PYTHON:-/usr/bin/python3}" "$root/scripts/plot_stability_map.py" "$csv" "$png" "library commit $rev"
mv "$tmp" "$out"
trap - EXIT
rm -f "$csv"
echo "wrote $out and $png in $(( $(date +%s) - start )) s" >&2
