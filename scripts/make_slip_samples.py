#!/usr/bin/env python3
"""Writes tests/cli/data/slip_rheocompass_two_steps.csv: an Anton Paar RheoCompass standard-layout
export (UTF-16LE + BOM, TAB, CRLF, layout of ../shared/docs/formats.md section 2a) with two slip
intervals of one fruit pair (two repeats), from the exact torsion master curve computed here with
mpmath (independently of the C++ code): x(kp) = 3/(4 pi) (K(k) - E(k)), f(kp) = (4/pi) int_kp^1
t^2 E(sqrt(1 - t^2)) dt, M = mu P a f(G a^2 beta/(mu P)) (static ramp, eta = 0).

Truth: interval 1 mu = 0.26, interval 2 mu = 0.28; P = 15 N, a = 4 mm, G = 3 MPa; 20 points at
rest before each ramp, torque offset 0.05 mN.m, torque noise 1 % of the plateau, normal-force
noise 0.05 N (seeded); twist in mrad to 400 mrad (4.9 twist scales)."""
import math
import random

import mpmath as mp

mp.mp.dps = 30
P, A, G, OFFSET = 15.0, 4e-3, 3e6, 0.05e-3


def x_of_kp(kp):
    k = mp.sqrt(1 - kp * kp)
    return 3 / (4 * mp.pi) * (mp.ellipk(k * k) - mp.ellipe(k * k))


def f_of_kp(kp):
    return 4 / mp.pi * mp.quad(lambda t: t * t * mp.ellipe(1 - t * t), [kp, 1])


def f_of_x(x):
    if x <= 0:
        return mp.mpf(0)
    if x > 8:
        return 3 * mp.pi / 16
    # kp from x: bisection in log kp (x decreases as kp grows)
    lo, hi = mp.mpf("1e-300"), mp.mpf(1) - mp.mpf("1e-25")
    for _ in range(200):
        mid = mp.sqrt(lo * hi) if hi < 0.5 else (lo + hi) / 2
        if x_of_kp(mid) > x:
            lo = mid
        else:
            hi = mid
        if hi - lo < mp.mpf("1e-20") * hi:
            break
    return f_of_kp((lo + hi) / 2)


def interval(mu, rng, n_rest=20, n=200, beta_max=0.4, dt=0.05):
    plateau = 3 * math.pi / 16 * mu * P * A
    rows = []
    for i in range(n_rest + n):
        k = i - n_rest
        beta = 0.0 if k <= 0 else beta_max * k / (n - 1)
        M = 0.0 if k <= 0 else float(mu * P * A * f_of_x(mp.mpf(G * A * A * beta / (mu * P))))
        M += OFFSET + rng.gauss(0, 0.01 * plateau)
        rows.append((i * dt, beta * 1e3, M * 1e3, P + rng.gauss(0, 0.05)))
    return rows


def main():
    rng = random.Random(20261215)
    lines = ["Project:\tSlip test | twistfit synthetic, 12/15/2026 | 1", "", "Test:\tApple pair slip", ""]
    for idx, mu in ((1, 0.26), (2, 0.28)):
        rows = interval(mu, rng)
        lines += [f"Result:\tSlip {idx}", "", f"Interval and data points:\t{idx}\t{len(rows)}",
                  "Interval data:\tPoint No.\tTime\tDeflection Angle\tTorque\tNormal Force\tStatus",
                  "\t\t\t\t\t\t", "\t\t[s]\t[mrad]\t[mN\u00b7m]\t[N]\t"]
        for j, (t, b, m, p) in enumerate(rows, 1):
            lines.append(f"\t{j}\t{t:.3f}\t{b:.6g}\t{m:.6g}\t{p:.5g}\tDy_auto")
        lines.append("")
    text = "\r\n".join(lines) + "\r\n"
    with open("tests/cli/data/slip_rheocompass_two_steps.csv", "wb") as f:
        f.write(b"\xff\xfe" + text.encode("utf-16-le"))


if __name__ == "__main__":
    main()
