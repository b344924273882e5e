#!/usr/bin/python3
"""Charts and tables of scripts/fit_speed_accuracy.sh (issue 13), from what it measured.

Usage: fit_speed_accuracy_report.py FIGDIR RUNDIR
  FIGDIR/fit_methods.csv       (twistfit_fit_methods --csv)         -> FIGDIR/fit_methods.png
  RUNDIR/python_route.json     (python_route.py compare)            -> FIGDIR/python_route.png
  RUNDIR/batch.json            (the many-files timings)                + FIGDIR/python_route.md
  RUNDIR/machine.txt           (machine and load, one line)
"""
import csv
import json
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SHORT = {  # legend labels
    "fast, LM, QR, compressed (engine default)": "fast LM compressed (default)",
    "twistfit fit default (model auto)": "twistfit fit (model auto)",
    "exact, LM, QR, compressed (reference)": "exact LM compressed",
}


def method_chart(figdir):
    rows = list(csv.DictReader(open(os.path.join(figdir, "fit_methods.csv"))))
    sizes = sorted({int(r["points"]) for r in rows})
    methods = list(dict.fromkeys(r["method"] for r in rows))
    fig, axes = plt.subplots(1, len(sizes), figsize=(5.2 * len(sizes), 5.4), sharey=True)
    cmap = plt.get_cmap("tab20")
    for ax, n in zip(axes, sizes):
        for k, m in enumerate(methods):
            sel = [r for r in rows if r["method"] == m and int(r["points"]) == n]
            if not sel:
                continue
            fits = sum(int(r["fits"]) for r in sel)
            err = math.sqrt(sum(int(r["fits"]) * float(r["rms_err_all"]) ** 2 for r in sel) / fits)
            ms = sorted(float(r["cpu_ms_median"]) for r in sel)[len(sel) // 2]
            ok = sum(int(r["fits"]) * float(r["ok_frac"]) for r in sel) / fits
            marker = "o" if ok > 0.9 else "x"
            ax.scatter(ms, 100 * err, s=70, color=cmap(k % 20), marker=marker,
                       label=SHORT.get(m, m) + ("" if ok > 0.9 else " (ok %.0f %%)" % (100 * ok)))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title("%s points" % format(n, ","))
        ax.set_xlabel("CPU time per fit [ms] (median)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("RMS relative error of mu, G, eta against the truth [%]")
    handles, labels = [], []
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8.5, frameon=False)
    fig.suptitle("Whole torsion fits: error against time, one point per method "
                 "(ramp + quarter oscillation, noise 0.5-5 %; x = not ok in most fits)", fontsize=11)
    fig.tight_layout(rect=(0, 0.16, 1, 0.95))
    fig.savefig(os.path.join(figdir, "fit_methods.png"), dpi=110)


def fmt(v, spec="%.4g"):
    return "-" if v is None else spec % v


def route_tables(figdir, rundir):
    pr = json.load(open(os.path.join(rundir, "python_route.json")))
    batch = json.load(open(os.path.join(rundir, "batch.json")))
    machine = open(os.path.join(rundir, "machine.txt")).read().strip()
    out = ["## twistfit and the Python route (SciPy + lmfit) on the same files", "",
           "Measured by `scripts/fit_speed_accuracy.sh` on " + machine + ".", "",
           "Files: synthetic loading curves with 2 % noise, truth from `twistfit predict --evaluator exact` "
           "(seed Fig. 3, a = 5 mm given). twistfit: `twistfit fit FILE --a 5mm --model viscoelastic`. "
           "Python: lmfit `leastsq` (MINPACK LM, numeric Jacobian) on the same model, literal "
           "(brentq + quad per point) or tabulated (a cubic spline of the master curve, built in %.2f s at "
           "start-up). Times: whole process (median of 5 for twistfit, 1 for Python) and in-process per fit "
           "(after start-up: Python median of 3 `minimize` calls; twistfit per file of a 40-file `batch --jobs 1` "
           "of %s, reading included). Intervals: 95 %%, Wald (Python: lmfit stderr x t)." %
           (pr["table_build_s"], pr["twistfit_in_process_file"]), "",
           "| file | route | result | whole process [s] | in-process [ms] | mu [95 %] | G [MPa, 95 %] | eta [Pa.s, 95 %] |",
           "| --- | --- | --- | ---: | ---: | --- | --- | --- |"]
    for r in pr["rows"]:
        if "error" in r:
            res = "**fails**: " + r["error"].split(":")[1].strip()[:110]
            out.append("| %s | %s | %s | %s | - | - | - | - |" % (r["file"], r["route"], res, fmt(r.get("process_s"), "%.2f")))
            continue
        res = r.get("status") or ("converged" if r.get("success") else "**not converged**: " + r.get("message", ""))
        inproc = r.get("seconds")
        if r["route"] == "twistfit" and r["file"] == pr["twistfit_in_process_file"]:
            inproc = pr["twistfit_in_process_s"]
        cells = []
        for name, scale in (("mu", 1), ("G", 1e-6), ("eta", 1)):
            v, lo, hi = r.get(name), r.get(name + "_lo"), r.get(name + "_hi")
            cells.append("%s [%s, %s]" % (fmt(v * scale if v is not None else None), fmt(lo * scale if lo is not None else None),
                                          fmt(hi * scale if hi is not None else None)))
        out.append("| %s | %s | %s | %s | %s | %s |" % (r["file"], r["route"], res, fmt(r.get("process_s"), "%.2f"),
                                                        fmt(1e3 * inproc if inproc else None, "%.3g"), " | ".join(cells)))
    nt = pr["naive_table"]
    out += ["", "Failures of the Python route, shown on purpose: the literal route's bracket k <= 1 - 1e-14 "
            "holds x <= %.4f only, so brentq stops (no sign change) on any file that reaches further into slip; "
            "a naive table taken down to kp = 1e-300 has %d of %d nodes with x = inf (K = ellipkm1(kp^2) = inf "
            "where kp^2 underflows: largest such kp %.3g). Both are pinned by `python_route.py self-test` "
            "(ctest `python_route_self_test`)." % (pr["x_max_literal"], nt["infinite_x"], nt["nodes"],
                                                   nt["largest_kp_with_inf"] or float("nan")), "",
            "### Many files: one `twistfit batch` against one Python process looping over the same files", "",
            "| files | twistfit batch --jobs 1 [s] | --jobs 2 [s] | Python loop, tabulated [s] | ratio (Python / twistfit, 1 job) |",
            "| ---: | ---: | ---: | ---: | ---: |"]
    for b in batch:
        out.append("| %d | %.2f | %.2f | %.1f | %.0f |" % (b["files"], b["twistfit_jobs1_s"], b["twistfit_jobs2_s"],
                                                         b["python_s"], b["python_s"] / b["twistfit_jobs1_s"]))
    open(os.path.join(figdir, "python_route.md"), "w").write("\n".join(out) + "\n")

    # Chart: time per fit, per file and route (log scale), whole process and in-process.
    files = list(dict.fromkeys(r["file"] for r in pr["rows"]))
    routes = ["twistfit", "tabulated", "literal"]
    fig, ax = plt.subplots(figsize=(10, 4.8))
    width = 0.13
    colors = {"twistfit": "#1b9e77", "tabulated": "#7570b3", "literal": "#d95f02"}
    for i, f in enumerate(files):
        for j, route in enumerate(routes):
            r = next((q for q in pr["rows"] if q["file"] == f and q["route"] == route), None)
            if r is None:
                continue
            x0 = i + (j - 1) * 2.2 * width
            inproc = r.get("seconds")
            if route == "twistfit" and f == pr["twistfit_in_process_file"]:
                inproc = pr["twistfit_in_process_s"]
            if "error" in r:
                ax.text(x0 + width / 2, 2e-4, "fails", rotation=90, ha="center", va="bottom", fontsize=8, color=colors[route])
            else:
                ax.bar(x0, r["process_s"], width, color=colors[route], label=route + ", whole process" if i == 0 else None)
                if inproc:
                    ax.bar(x0 + width, inproc, width, color=colors[route], alpha=0.45, hatch="//",
                           label=route + ", in-process" if i == 0 or route == "twistfit" and f == pr["twistfit_in_process_file"] else None)
    ax.set_yscale("log")
    ax.set_ylim(1e-4, None)
    ax.set_xticks(range(len(files)))
    ax.set_xticklabels(files)
    ax.set_ylabel("time per fit [s]")
    ax.set_title("Time per fit: twistfit and the Python route (SciPy + lmfit) on the same files")
    h, lab = ax.get_legend_handles_labels()
    uniq = dict(zip(lab, h))
    ax.legend(uniq.values(), uniq.keys(), fontsize=8, ncol=2)
    ax.grid(True, axis="y", which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(figdir, "python_route.png"), dpi=110)


def main(argv):
    figdir, rundir = argv[1], argv[2]
    method_chart(figdir)
    route_tables(figdir, rundir)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
