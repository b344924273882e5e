#!/usr/bin/env python3
"""Heatmap of the stability map (scripts/stability_map.sh): cells (rows) x metrics (columns).

Usage: plot_stability_map.py TABLE.csv OUT.png [SUBTITLE]
Colour: how good the metric is (green good, red bad) on a per-metric scale (for wrong physics a
high `ok` fraction is bad); silent wrong
answers are outlined and their count printed in bold red. The PNG is written to a temporary
file and renamed (no half-written image)."""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLUMNS = [  # (csv key, label, goodness(value) in [0, 1], text)
    ("ok", "ok", lambda v: v, lambda v: f"{100 * v:.0f}"),
    ("quiet_ok", "ok, no\nwarning", lambda v: v, lambda v: f"{100 * v:.0f}"),
    ("err_mu", "err mu\n%", lambda v: 1 - min(1, abs(v) / 0.05), lambda v: f"{100 * v:+.1f}"),
    ("err_G", "err G\n%", lambda v: 1 - min(1, abs(v) / 0.2), lambda v: f"{100 * v:+.0f}"),
    ("err_eta", "err eta\n%", lambda v: 1 - min(1, abs(v) / 0.5), lambda v: f"{100 * v:+.0f}"),
    ("cov_mu", "cover\nmu %", lambda v: 1 - min(1, abs(v - 0.95) / 0.3), lambda v: f"{100 * v:.0f}"),
    ("cov_G", "cover\nG %", lambda v: 1 - min(1, abs(v - 0.95) / 0.3), lambda v: f"{100 * v:.0f}"),
    ("cov_eta", "cover\neta %", lambda v: 1 - min(1, abs(v - 0.95) / 0.3), lambda v: f"{100 * v:.0f}"),
    ("used", "points\nused %", lambda v: v, lambda v: f"{100 * v:.0f}"),
    ("ok_wrong", "ok but\nwrong", None, None),
    ("silent", "silent\nwrong", None, None),
]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    with open(sys.argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    subtitle = sys.argv[3] if len(sys.argv) > 3 else ""
    n, m = len(rows), len(COLUMNS)
    good = np.full((n, m), np.nan)
    fig, ax = plt.subplots(figsize=(11, 0.26 * n + 1.6))
    for i, r in enumerate(rows):
        fits = int(r["fits"])
        for j, (key, _, score, text) in enumerate(COLUMNS):
            v = float(r[key])
            if key == "ok_wrong":
                k = int(r[key])
                good[i, j] = 1.0 - min(1.0, k / max(1, fits))
                ax.text(j, i, f"{k}/{fits}" if k else "0", ha="center", va="center", fontsize=7)
                continue
            if key == "silent":
                silent = int(r[key])
                good[i, j] = 1.0 if silent == 0 else 0.0
                ax.text(j, i, f"{silent}/{fits}" if silent else "0", ha="center", va="center", fontsize=7,
                        color="white" if silent else "black", fontweight="bold" if silent else "normal")
                if silent:
                    ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="black", lw=1.5))
                continue
            if math.isnan(v):
                ax.text(j, i, "–", ha="center", va="center", fontsize=7)
                continue
            g = score(v)
            if r["kind"] == "wrong_physics" and key in ("ok", "quiet_ok"):
                g = 1 - g  # no truth exists: a quiet ok is the failure
            good[i, j] = max(0.0, min(1.0, g))
            ax.text(j, i, text(v), ha="center", va="center", fontsize=6.5)
    ax.imshow(np.ma.masked_invalid(good), cmap="RdYlGn", vmin=0, vmax=1, aspect="auto")
    labels = []
    for r in rows:
        tag = {"clean": " [clean]", "wrong_physics": ""}.get(r["kind"], "")
        labels.append(f"{r['group']}: {r['cell']}{tag}")
    ax.set_yticks(range(n), labels, fontsize=7)
    ax.set_xticks(range(m), [c[1] for c in COLUMNS], fontsize=7)
    ax.xaxis.tick_top()
    for i, r in enumerate(rows):
        if int(r["silent"]):
            ax.get_yticklabels()[i].set_color("darkred")
    ax.set_title("twistfit stability map: green = good; boxed = silent wrong answers (ok, no warning, wrong)"
                 + (f"\n{subtitle}" if subtitle else ""), fontsize=8)
    fig.tight_layout()
    out = sys.argv[2]
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, out)


if __name__ == "__main__":
    main()
