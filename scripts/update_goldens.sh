#!/usr/bin/env bash
# update_goldens.sh — rewrites the golden JSON files of tests/golden/ from the current build,
# after a reviewed change of a command's JSON (schema or results). tests/cli/test_golden.cc
# compares against them key by key; `git diff tests/golden` then shows what changed.
#
# Usage: scripts/update_goldens.sh [NAME...]   (default: every entry of tests/golden/manifest.json)
# Env:   BUILD_DIR (default build), TWISTFIT_SHARED_DIR (default ../shared beside the checkout).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
shared="${TWISTFIT_SHARED_DIR:-$(cd "$root/.." && pwd)/shared}"
cmake --build "$build" -j"${JOBS:-2}" --target twistfit >&2
python3 - "$root" "$build/apps/twistfit/twistfit" "$shared" "$@" <<'PY'
import json, os, subprocess, sys
root, binary, shared, *names = sys.argv[1:]
manifest = json.load(open(os.path.join(root, "tests/golden/manifest.json")))
entries = [e for e in manifest["goldens"] if not names or e["name"] in names]
missing = set(names) - {e["name"] for e in entries}
if missing:
    sys.exit("update_goldens: no such golden: " + ", ".join(sorted(missing)))

def unsub(v):
    if isinstance(v, str):
        return v.replace(shared, "${SHARED}")
    if isinstance(v, list):
        return [unsub(x) for x in v]
    if isinstance(v, dict):
        return {k: unsub(x) for k, x in v.items()}
    return v

for e in entries:
    args = [a.replace("${SHARED}", shared) for a in e["args"]]
    p = subprocess.run([binary] + args, cwd=root, capture_output=True, text=True)
    if p.returncode != e["exit_code"]:
        sys.exit("update_goldens: %s exited %d, the manifest expects %d:\n%s"
                 % (e["name"], p.returncode, e["exit_code"], p.stderr))
    out = unsub(json.loads(p.stdout))
    path = os.path.join(root, "tests/golden", e["name"] + ".json")
    with open(path + ".tmp", "w") as f:
        json.dump(out, f, indent=2, ensure_ascii=False)
        f.write("\n")
    os.replace(path + ".tmp", path)
    print("wrote", os.path.relpath(path, root), file=sys.stderr)
PY
git -C "$root" diff --stat -- tests/golden >&2 || true
