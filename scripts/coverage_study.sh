#!/usr/bin/env bash
# coverage_study.sh — Monte-Carlo coverage of the torsion fit's 95 % intervals (issue 4): builds
# twistfit_coverage_study (apps/studies) and runs it; writes the markdown report to
# data/figures/coverage.md (the README quotes it).
#
# Usage: scripts/coverage_study.sh [BUILD_DIR]
#   BUILD_DIR defaults to build-study; it is configured (Release, no tests) when it has no
#   CMakeCache.txt, and the target is (re)built unless SKIP_BUILD=1.
# Environment: REPLICATES (default 2000, at least 500 for the issue), SEED (20261213),
#   THREADS (0 = all cores), SIGMA (noise sd / plateau, 0.02), RHO (0.9), POINTS (300),
#   OUT (data/figures/coverage.md).
# Long: ~24 fits per replicate; on 2 cores 2000 replicates take a few minutes. In the background:
#   nohup scripts/coverage_study.sh > /tmp/coverage.log 2>&1 &
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build-study}"
out="${OUT:-$root/data/figures/coverage.md}"
replicates="${REPLICATES:-2000}"
if (( replicates < 500 )); then
  echo "coverage_study.sh: REPLICATES=$replicates: the issue asks for at least 500" >&2
fi

# The library's state as it is built (other work may be in progress in the tree).
rev="$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
dirty="$(git -C "$root" status --porcelain --untracked-files=no -- src 2>/dev/null | awk '{print $2}' | tr '\n' ' ' | sed 's/ $//')"
if [[ "${SKIP_BUILD:-0}" != 1 ]]; then
  if [[ ! -f "$build/CMakeCache.txt" ]]; then
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF
  fi
  cmake --build "$build" -j"${JOBS:-2}" --target twistfit_coverage_study
fi
exe="$build/apps/studies/twistfit_coverage_study"
[[ -x "$exe" ]] || { echo "coverage_study.sh: $exe not built" >&2; exit 1; }

mkdir -p "$(dirname "$out")"
tmp="$(mktemp "${out}.XXXXXX")"
trap 'rm -f "$tmp"' EXIT
{
  "$exe" --replicates "$replicates" --seed "${SEED:-20261213}" --threads "${THREADS:-0}" \
    --sigma "${SIGMA:-0.02}" --rho "${RHO:-0.9}" --points "${POINTS:-300}"
  echo
  echo "Library: commit $rev${dirty:+, with uncommitted changes in $dirty}; $(uname -m), $(c++ --version | head -1); run $(date -u +%Y-%m-%dT%H:%MZ)."
} > "$tmp"
mv "$tmp" "$out"
trap - EXIT
echo "wrote $out" >&2
