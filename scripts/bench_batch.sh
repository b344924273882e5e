#!/usr/bin/env bash
# The batch benchmark (issue 11): N samples of POINTS points as TRIOS text files (a viscoelastic
# fit of each with a given, default starts, Wald intervals), run by `twistfit batch` with 1 and 2
# jobs into a fresh --out; then the same batch again (every result reused from the store), and
# the peak memory at several batch sizes. Prints a table: wall time, speed-up, per-sample thread
# time of each phase (read, hash, parse, fit, store: the fitting threads' part, writer: the
# store's writer thread, the summaries streamed by the fitting threads), the output left after
# the last fit and the store's close, peak RSS; and, as the
# ceiling of a second job on this machine, two independent --jobs 1 processes on the two halves.
# Usage: scripts/bench_batch.sh [BUILD_DIR]   (N=1000 POINTS=300 SIZES="250 1000 2000" by default)
# Not a test: nothing passes or fails. The files go to ${TMPDIR:-/tmp}/twistfit_bench_batch.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
N=${N:-1000}
POINTS=${POINTS:-300}
SIZES=${SIZES:-"250 1000 2000"}
TW="$BUILD/apps/twistfit/twistfit"
[ -x "$TW" ] || { echo "bench_batch: build $TW first (cmake --build $BUILD --target twistfit)" >&2; exit 2; }
WORK=${TMPDIR:-/tmp}/twistfit_bench_batch
MAXN=$N
for s in $SIZES; do ((s > MAXN)) && MAXN=$s; done
mkdir -p "$WORK"

# MAXN files: 10 clean curves from the exact model (mu 0.22..0.31), seeded noise per file.
python3 - "$TW" "$WORK" "$MAXN" "$POINTS" "$N $SIZES" <<'PY'
import os, random, subprocess, sys
tw, work, n, points = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
data = os.path.join(work, "data")
stamp = os.path.join(work, "data.%d.%d" % (n, points))
if not os.path.exists(stamp):
    os.makedirs(data, exist_ok=True)
    betas = [0.3 * i / (points - 1) for i in range(points)]
    curves = []
    for k in range(10):
        out = subprocess.run([tw, "predict", "--evaluator", "exact", "--omega", "0.05", "--beta-list",
                              ",".join(repr(b) for b in betas), "--mu", str(0.22 + 0.01 * k), "--G=3.42MPa",
                              "--eta=6658Pa.s", "--a=5mm", "--P=20.05N"], check=True, capture_output=True,
                             text=True).stdout.splitlines()[1:]
        curves.append([float(r.split(",")[2]) for r in out])
    for i in range(n):
        rng = random.Random(i)
        lines = ["Filename\tbench_%05d" % i, "[step]", "Torsion ramp - 1",
                 "Torque\tDisplacement\tVelocity\tStep time\tAxial force", "\u00b5N.m\trad\trad/s\ts\tN"]
        for b, m in zip(betas, curves[i % 10]):
            lines.append("%.6g\t%.6e\t0.05\t%.6g\t%.6g" % ((m + rng.gauss(0, 0.05e-3)) * 1e6, b, b / 0.05,
                                                          20.05 + rng.gauss(0, 0.02)))
        with open(os.path.join(data, "s%05d.txt" % i), "w", encoding="utf-8") as f:
            f.write("\n".join(lines) + "\n")
    open(stamp, "w").close()
for size in sorted({int(s) for s in sys.argv[5].split()}):
    with open(os.path.join(work, "manifest_%d.csv" % size), "w") as f:
        f.write("sample,file,group\n")
        for i in range(size):
            f.write("s%05d,data/s%05d.txt,g%d\n" % (i, i, i % 4))
PY

# run JOBS SIZE OUT [extra...] -> "wall maxrss_kB" on fd 3, the --timing lines in $WORK/timing.txt
run() {
  local jobs=$1 size=$2 out=$3
  shift 3
  /usr/bin/time -f "%e %M" -o "$WORK/time.txt" "$TW" batch "$WORK/manifest_$size.csv" --a 5mm --model viscoelastic \
    --jobs "$jobs" --out "$out" --timing "$@" >/dev/null 2>"$WORK/timing.txt" || [ $? -eq 1 ]
  cat "$WORK/time.txt"
}
phase() { grep -o "$1 [0-9.]* us" "$WORK/timing.txt" | awk '{print $2}'; }
output_s() { grep -o "output [0-9.]* s" "$WORK/timing.txt" | awk '{print $2}'; }
close_s() { grep -o "store close [0-9.]* s" "$WORK/timing.txt" | awk '{print $3}'; }
# thread-seconds of one phase ($1: hash, writer) per sample in us
per_sample() { awk -v n="$N" -v k="$1" '/thread-seconds/ { for (i = 1; i <= NF; ++i) if ($i == k) print 1e6 * $(i + 1) / n }' "$WORK/timing.txt"; }

echo "== twistfit batch: $N samples x $POINTS points, viscoelastic, a given, Wald ($(nproc) CPUs, load $(cut -d' ' -f1 /proc/loadavg)) =="
printf "  %-28s %8s %8s %9s %9s %9s %9s %9s %9s %9s %9s %9s\n" "run" "wall s" "speedup" "parse us" "fit us" "store us" "writer us" "hash us" "summ us" "output s" "close s" "RSS MB"
wall1=""
for jobs in 1 2; do
  rm -rf "$WORK/out"
  read -r wall rss < <(run "$jobs" "$N" "$WORK/out" --no-plots)
  [ -z "$wall1" ] && wall1=$wall
  printf "  %-28s %8s %8.2f %9s %9s %9s %9.1f %9.1f %9s %9s %9s %9.1f\n" "fresh, --jobs $jobs" "$wall" "$(echo "$wall1 / $wall" | bc -l)" \
    "$(phase parse)" "$(phase fit)" "$(phase store)" "$(per_sample writer)" "$(per_sample hash)" "$(phase summaries)" \
    "$(output_s)" "$(close_s)" "$(echo "$rss / 1024" | bc -l)"
done
# The machine's own ceiling for two jobs: two independent processes, --jobs 1 each on half the
# samples (--shard 1/2, 2/2: no shared store, no shared output), started together; wall time
# until both are done. What --jobs 2 could reach if nothing in the process were serial.
rm -rf "$WORK/sh1" "$WORK/sh2"
t0=$(date +%s.%N)
for k in 1 2; do
  "$TW" batch "$WORK/manifest_$N.csv" --a 5mm --model viscoelastic --jobs 1 --shard "$k/2" --out "$WORK/sh$k" \
    --no-plots >/dev/null 2>&1 &
done
wait
wall=$(echo "$(date +%s.%N) - $t0" | bc -l)
printf "  %-28s %8.2f %8.2f\n" "2 processes x --jobs 1, 1/2" "$wall" "$(echo "$wall1 / $wall" | bc -l)"
rm -rf "$WORK/sh1" "$WORK/sh2"
read -r wall rss < <(run 2 "$N" "$WORK/out" --no-plots)
printf "  %-28s %8s %8s %9s %9s %9s %9s %9s %9s %9s %9s %9.1f\n" "rerun, all reused, --jobs 2" "$wall" "-" "-" "-" "-" "-" "-" "-" \
  "$(output_s)" "$(close_s)" "$(echo "$rss / 1024" | bc -l)"
read -r wall rss < <(run 2 "$N" "$WORK/out")
printf "  %-28s %8s %8s %9s %9s %9s %9s %9s %9s %9s %9s %9.1f\n" "rerun + 4 group plots" "$wall" "-" "-" "-" "-" "-" "-" "-" \
  "$(output_s)" "$(close_s)" "$(echo "$rss / 1024" | bc -l)"
echo "== peak memory against the number of samples (--jobs 2, fresh) =="
for size in $SIZES; do
  rm -rf "$WORK/out_$size"
  read -r wall rss < <(run 2 "$size" "$WORK/out_$size" --no-plots)
  printf "  %6d samples: wall %6s s, peak RSS %7.1f MB\n" "$size" "$wall" "$(echo "$rss / 1024" | bc -l)"
  rm -rf "$WORK/out_$size"
done
