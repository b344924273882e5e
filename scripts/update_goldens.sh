#!/usr/bin/env bash
# update_goldens.sh — rewrites the golden files of tests/golden/ from the current build, after a
# reviewed change of a command's output (schema or results). tests/cli/test_golden.cc compares
# against them key by key; `git diff tests/golden` then shows what changed. The test itself writes
# them (TWISTFIT_UPDATE_GOLDENS=1), so the documents are made by the code that compares them.
#
# Usage: scripts/update_goldens.sh [NAME...]   (default: every entry of tests/golden/manifest.json)
# Env:   BUILD_DIR (default build), JOBS (default 2).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
cmake --build "$build" -j"${JOBS:-2}" --target twistfit test_golden >&2
known="$(python3 -c 'import json, sys; print(" ".join(e["name"] for e in json.load(open(sys.argv[1]))["goldens"]))' \
  "$root/tests/golden/manifest.json")"
filter="Commands/Golden.*"
if [ $# -gt 0 ]; then
  filter=""
  for name in "$@"; do
    case " $known " in *" $name "*) ;; *) echo "update_goldens: no such golden: $name (known: $known)" >&2; exit 2 ;; esac
    filter="${filter:+$filter:}Commands/Golden.OutputMatchesKeyByKey/$name"
  done
fi
TWISTFIT_UPDATE_GOLDENS=1 "$build/tests/cli/test_golden" --gtest_filter="$filter" --gtest_brief=1 >&2
git -C "$root" status --short -- tests/golden >&2 || true
git -C "$root" diff --stat -- tests/golden >&2 || true
