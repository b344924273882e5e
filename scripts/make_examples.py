#!/usr/bin/env python3
"""Writes the bundled example exports in data/examples/ (TA TRIOS text layout).

Synthetic torsion tests of two apples pressed together, with the parameters of the seed's
Fig. 3 (G = 3.42 MPa, eta = 6658 Pa s, mu = 0.27, P = 20.05 N, a = 5 mm): a constant-rate twist
ramp at 0.05 rad/s and one at 0.2 rad/s. The clean curve comes from `twistfit predict
--evaluator exact`; seeded Gaussian noise (0.05 mN.m on torque, 0.02 N on the axial force) is
added here. Usage: scripts/make_examples.py BUILD_DIR/apps/twistfit/twistfit
"""
import random
import subprocess
import sys

TWISTFIT = sys.argv[1] if len(sys.argv) > 1 else "build/apps/twistfit/twistfit"
PARAMS = dict(mu="0.27", G="3.42MPa", eta="6658Pa.s", a="5mm", P="20.05N")


def write(path, omega, n, beta_max, seed):
    rng = random.Random(seed)
    betas = [beta_max * i / (n - 1) for i in range(n)]
    out = subprocess.run(
        [TWISTFIT, "predict", "--evaluator", "exact", "--omega", repr(omega),
         "--beta-list", ",".join(repr(b) for b in betas)]
        + [f"--{k}={v}" for k, v in PARAMS.items()],
        check=True, capture_output=True, text=True).stdout.splitlines()[1:]
    lines = [
        "Filename\tapple_pair_%s" % path.split("/")[-1].split(".")[0],
        "Instrument name\tAR1000N (synthetic example)",
        "Operator\ttwistfit",
        "rundate\t13/12/2026",
        "Procedure name\tTorsion ramp",
        "[step]",
        "Torsion ramp - 1",
        "Torque\tDisplacement\tVelocity\tStep time\tTemperature\tAxial force",
        "\u00b5N.m\trad\trad/s\ts\t\u00b0C\tN",
    ]
    for row in out:
        beta, w, torque = (float(v) for v in row.split(",")[:3])
        t = beta / omega
        torque_noisy = torque + rng.gauss(0, 0.05e-3)
        force = 20.05 + rng.gauss(0, 0.02)
        lines.append("%.6g\t%.6e\t%.6g\t%.6g\t32768.00\t%.6g" % (torque_noisy * 1e6, beta, w, t, force))
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        f.write("\n".join(lines) + "\n\n")


write("data/examples/apple_pair_slow.txt", 0.05, 301, 0.3, 1)
write("data/examples/apple_pair_fast.txt", 0.2, 301, 0.3, 2)
