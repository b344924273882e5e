#!/usr/bin/env bash
# speed_accuracy_chart.sh — one chart of accuracy against speed, one point per master-curve
# evaluator: x = ns per evaluation (bench_model, scalar calls on 1000 sorted points in [0, 4],
# median of repetitions), y = worst relative error of f in eps over the 2719-row mpmath table
# (scripts/accuracy_summary.sh; rows where an evaluator returns NaN are
# counted and shown in the label, not plotted).
#
# Usage: scripts/speed_accuracy_chart.sh [BUILD_DIR]
#   BUILD_DIR defaults to build-chart; it is configured (Release) and the two targets are built
#   if needed. Writes data/figures/speed_accuracy.{json,png}; raw outputs go to BUILD_DIR/chart/.
# Needs: cmake, a C++20 compiler, Google Benchmark, python3 (stdlib only), gnuplot.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build-chart}"
out_dir="$root/data/figures"
raw="$build/chart"
mkdir -p "$out_dir" "$raw"

if [[ ! -x "$build/bench/bench_model" || ! -x "$build/tests/model/accuracy_summary" ]]; then
  if [[ ! -f "$build/CMakeCache.txt" ]]; then
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
  fi
  cmake --build "$build" -j"${JOBS:-2}" --target bench_model accuracy_summary
fi

echo "== benchmark" >&2
"$build/bench/bench_model" --benchmark_filter='^master/' --benchmark_repetitions="${REPS:-5}" \
  --benchmark_min_time="${MIN_TIME:-0.2}" --benchmark_report_aggregates_only=true \
  --benchmark_format=json --benchmark_out_format=json --benchmark_out="$raw/bench_model.json" \
  > /dev/null

echo "== accuracy" >&2
"$root/scripts/accuracy_summary.sh" "$raw/accuracy.json" "$build" 2> "$raw/accuracy.log"

python3 - "$raw/bench_model.json" "$raw/accuracy.json" "$out_dir/speed_accuracy.json" \
  "$raw/points.dat" <<'EOF'
import json, sys
bench_path, acc_path, out_path, dat_path = sys.argv[1:5]
bench = json.load(open(bench_path))
acc = json.load(open(acc_path))

def ns_per_eval(name):
    """Median over repetitions (or the single run when there was one repetition)."""
    runs = [b for b in bench["benchmarks"] if b.get("run_name", "").split("/iterations:")[0] == name]
    for b in runs:
        if b.get("aggregate_name") == "median":
            return 1e9 / b["items_per_second"]
    for b in runs:
        if b.get("run_type") == "iteration":
            return 1e9 / b["items_per_second"]
    raise SystemExit("no benchmark result for %s in %s" % (name, bench_path))

rows = []
for e in acc["evaluators"]:
    n = e["name"]
    rows.append({
        "name": n,
        "ns_per_eval_sorted": ns_per_eval("master/%s/scalar/sorted" % n),
        "ns_per_eval_unsorted": ns_per_eval("master/%s/scalar/unsorted" % n),
        "ns_per_eval_batch_sorted": ns_per_eval("master/%s/batch/sorted" % n),
        **{k: v for k, v in e.items() if k != "name"},
    })
ctx = bench.get("context", {})
doc = {
    "what": "worst relative error of f (eps = 2^-52) over data/reference/master_curve_mp.csv "
            "against ns per EvaluateMaster call (1000 points in [0, 4], median)",
    "machine": {k: ctx.get(k) for k in ("host_name", "num_cpus", "mhz_per_cpu", "date")},
    "reference_rows": acc["rows"],
    "evaluators": rows,
}
json.dump(doc, open(out_path, "w"), indent=2)
with open(dat_path, "w") as fh, open(dat_path + ".labels.gp", "w") as gp:
    for r in rows:
        x, y = r["ns_per_eval_sorted"], r["f_max_ulp"]
        label = "%s\\n%.3g ns, %.3g eps" % (r["name"], x, y)
        if r["n_nan"]:
            label += "\\nNaN on %d of %d rows" % (r["n_nan"], r["n_rows"])
        elif r["n_invalid"]:
            label += "\\ninvalid on %d of %d rows" % (r["n_invalid"], r["n_rows"])
        fh.write("%g %g\n" % (x, y))
        gp.write('set label "%s" at %g,%g offset 1.2,0.9 left front\n' % (label, x, y))
print(json.dumps(rows, indent=1), file=sys.stderr)
EOF

term="png size 900,600"
if gnuplot -e "set terminal" 2>&1 | grep -q pngcairo; then term="pngcairo size 900,600 font 'Sans,10'"; fi
gnuplot <<EOF
set terminal $term
set output "$out_dir/speed_accuracy.png"
set title "twistfit master curve: accuracy against speed (one point per evaluator)"
set xlabel "time per evaluation of (f, f', f'', kp) [ns], scalar, 1000 sorted x in [0, 4]"
set ylabel "worst relative error of f over 2719 reference rows [eps = 2^{-52}]"
set logscale xy
set format y "10^{%L}"
set format x "10^{%L}"
set xrange [1:1e6]
set key top right
set yrange [0.1:1e17]
set grid
set arrow from 15, graph 0 to 15, graph 1 nohead dt 2 lc rgb "#1f77b4"
set label "fast budget 15 ns" at 17, 1e5 tc rgb "#1f77b4"
set arrow from 1000, graph 0 to 1000, graph 1 nohead dt 2 lc rgb "#2ca02c"
set label "exact budget 1 us" at 1150, 1e5 tc rgb "#2ca02c"
load "$raw/points.dat.labels.gp"
plot 4 with lines dt 2 lc rgb "#d62728" title "4 eps budget (exact, fast)", \
     "$raw/points.dat" using 1:2 with points pt 7 ps 1.6 lc rgb "black" notitle
EOF
echo "wrote $out_dir/speed_accuracy.png and $out_dir/speed_accuracy.json" >&2
