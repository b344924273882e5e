#!/usr/bin/env python3
"""Generate the high-precision reference table of the torsion master curve.

    x(kp)  = 3/(4 pi) (K(m) - E(m)),              m = k^2 = 1 - kp^2   (seed Eq. 10)
    f(kp)  = (4/pi) int_kp^1 t^2 E(1 - t^2) dt                          (../shared/docs/model.md)
    f'(x)  = (16/3) kp^3
    f''(x) = -(64 pi/3) kp^3 / E(m)
    cond   = 4 pi x / E(m)      condition number of the stiffness f'(x) with respect to x

K and E are mpmath's ellipk/ellipe, which take the *parameter* m = k^2 (DLMF 19.2.8 with
m = k^2). The C++ library (src/twistfit/model) uses term-by-term integrated series and a
Chebyshev fit; this generator deliberately takes another route: Newton's method for kp on
ellipk - ellipe evaluated at whatever precision removes the cancellation, and adaptive
tanh-sinh quadrature for f. A second, independent formula (Carlson: x = m R_D(0, kp^2, 1)/(4 pi),
DLMF 19.25.1) is evaluated for every row and must agree; so must the 25-digit table in
../shared/reference/master_curve.csv (recomputed from its kp column). The script exits
non-zero if any check fails.

Precision. The working variable is u = ln kp (u <= 0), so that both m = -expm1(2u) (near full
stick, m -> 0) and kp = exp(u) (near full slip, kp -> 0, far below the double range) are
represented without rounding. K - E ~ pi m/4 cancels about -log10(m) digits and m = 1 - kp^2
needs about -2 log10(kp) digits to be stored, so each evaluation raises mp.dps by that much on
top of the base BASE_DPS.

The x grid: every x is a double (Python float); the reference is computed at that exact
binary value (mpf(float) is exact), and x is written with repr(), which parses back to the
same double. Values whose magnitude is below 1e-5000 (below even the long double range, so
they round to 0 in every C++ floating type) are written as 0; this happens only for
x > ~2700 where kp = 4 exp(-1 - 4 pi x/3) (1 + O(kp^2)) is used instead of Newton (the relative
correction is far below 1e-1000 there).

Usage: python3 scripts/gen_master_reference.py [--out data/reference/master_curve_mp.csv]
       [--shared ../shared/reference/master_curve.csv] [--quick]
"""

import argparse
import datetime
import math
import os
import sys

import mpmath
from mpmath import mp, mpf

BASE_DPS = 50          # >= 40 significant digits after all cancellations
OUT_DIGITS = 30        # significant digits written
CROSS_DIGITS = 20      # required agreement with the shared 25-digit table
SELF_DIGITS = 35       # required agreement between the two x formulas
TINY = mpf(10) ** -5000
ASYMPTOTIC_X = 2700.0  # beyond: kp < 1e-4900, asymptotic kp; all outputs but f are 0 in C++


def extra_digits(u):
    """Digits lost to cancellation at u = ln kp."""
    m = -mpmath.expm1(2 * u)
    e = 0
    if m < 1:
        e = max(e, int(-mpmath.log10(m)) + 1)
    if u < -1:
        # storing m = 1 - kp^2 needs -2 log10 kp digits
        e = max(e, int(-2 * u / mpmath.log(10)) + 1)
    return e


def x_of_u(u):
    """x(kp) by K(m) - E(m) (mpmath ellipk/ellipe, parameter m), at raised precision."""
    with mpmath.extradps(extra_digits(u) + 10):
        kp2 = mpmath.exp(2 * u)
        m = -mpmath.expm1(2 * u)
        K = mpmath.ellipk(m)
        E = mpmath.ellipe(m)
        x = 3 * (K - E) / (4 * mpmath.pi)
        return +x, +E, +kp2, +m


def x_of_u_carlson(u):
    """Independent check: x = m R_D(0, kp^2, 1) / (4 pi) (DLMF 19.25.1), no cancellation."""
    kp2 = mpmath.exp(2 * u)
    m = -mpmath.expm1(2 * u)
    return m * mpmath.elliprd(0, kp2, 1) / (4 * mpmath.pi)


def solve_u(x):
    """u = ln kp with x(kp) = x; Newton in u (dx/du = -3 E/(4 pi)), safeguarded by a bracket."""
    x = mpf(x)
    # starting point: small twist x ~ 3 m/16, m ~ -2u; full slip kp ~ 4 exp(-1 - 4 pi x/3)
    if x < mpf('0.05'):
        u = -8 * x / 3
    else:
        u = mpmath.log(4) - 1 - 4 * mpmath.pi * x / 3
        u = min(u, mpf(-0.05))
    lo, hi = None, mpf(0)  # bracket in u; x(u) decreases: x(lo) > x > x(hi)
    tol = mpf(10) ** -(BASE_DPS - 5)
    for _ in range(200):
        xu, E, _, _ = x_of_u(u)
        r = xu - x
        if r > 0:
            lo = u if lo is None else max(lo, u)
        else:
            hi = min(hi, u)
        un = u + r * 4 * mpmath.pi / (3 * E)
        if not ((lo is None or un > lo) and un < hi):
            un = (lo + hi) / 2 if lo is not None else 2 * u
        if abs(un - u) <= tol * abs(u):
            return un
        u = un
    raise RuntimeError("Newton for kp did not converge at x = %r" % (float(x),))


def f_of_u(u):
    """f = (4/pi) int_kp^1 t^2 E(1 - t^2) dt by tanh-sinh quadrature in w = 1 - t on [0, 1 - kp]."""
    d = -mpmath.expm1(u)  # 1 - kp, accurate near full stick
    g = lambda w: (1 - w) ** 2 * mpmath.ellipe(w * (2 - w))
    if d <= mpf('0.5'):
        # scaled to [0, 1] so that the quadrature's error estimate is relative near full stick
        v, err = mpmath.quad(lambda s: g(d * s), [0, 1], error=True, maxdegree=10)
        v, err = d * v, d * err
    else:
        v, err = mpmath.quad(g, [0, mpf('0.5'), d], error=True, maxdegree=10)
    f = 4 * v / mpmath.pi
    if err > abs(v) * mpf(10) ** -(BASE_DPS - 8):
        raise RuntimeError("quadrature error %s at u = %s" % (mpmath.nstr(err, 3), mpmath.nstr(u, 10)))
    return f


def point(x):
    """Reference row for the double x >= 0: dict of mpf values."""
    if x > ASYMPTOTIC_X:
        u = mpmath.log(4) - 1 - 4 * mpmath.pi * mpf(x) / 3
        kp = mpmath.exp(u)
        return dict(x=mpf(x), f=3 * mpmath.pi / 16, dfdx=16 * kp ** 3 / 3,
                    d2fdx2=-64 * mpmath.pi * kp ** 3 / 3, kp=kp, cond=4 * mpmath.pi * mpf(x))
    u = solve_u(x)
    xu, E, kp2, m = x_of_u(u)
    xc = x_of_u_carlson(u)
    if abs(xc - mpf(x)) > abs(mpf(x)) * mpf(10) ** -SELF_DIGITS:
        raise RuntimeError("Carlson check failed at x = %r: %s" % (x, mpmath.nstr(xc, 40)))
    kp = mpmath.exp(u)
    kp3 = kp ** 3
    return dict(x=mpf(x), f=f_of_u(u), dfdx=16 * kp3 / 3, d2fdx2=-64 * mpmath.pi * kp3 / (3 * E),
                kp=kp, cond=4 * mpmath.pi * mpf(x) / E)


# d2fdx2 at x = 0: -(64 pi/3) / E(0) = -(64 pi/3)/(pi/2) = -128/3
def point_zero():
    return dict(x=mpf(0), f=mpf(0), dfdx=mpf(16) / 3, d2fdx2=-mpf(128) / 3, kp=mpf(1), cond=mpf(0))


def fmt(v):
    if v == 0 or abs(v) < TINY:
        return "0"
    return mpmath.nstr(v, OUT_DIGITS, min_fixed=-4, max_fixed=6, strip_zeros=False)


def logspace(a, b, n):
    la, lb = math.log10(a), math.log10(b)
    return [10.0 ** (la + (lb - la) * i / (n - 1)) for i in range(n)]


def linspace(a, b, n):
    return [a + (b - a) * i / (n - 1) for i in range(n)]


def both_sides(v, rel=(1e-12, 1e-9, 1e-6)):
    out = [v, math.nextafter(v, 0.0), math.nextafter(v, math.inf)]
    for r in rel:
        out += [v * (1 - r), v * (1 + r)]
    return out


def make_grid(quick=False):
    g = [5e-324, 1e-322, 1e-320, 1e-315, 1e-310, 2.2250738585072014e-308]
    n = lambda k: max(8, k // 10) if quick else k
    g += logspace(1e-300, 1e-3, n(600))         # full stick, 2 points per decade
    g += logspace(1e-3, 0.125, n(300))          # approaching the body
    g += linspace(0.0, 4.0, n(1001))[1:]        # the body, step 1/250
    g += logspace(0.1, 4.0, n(300))
    # both sides of every branch switch: 1/8 multiples (Chebyshev pieces), 3.25, 33/128, 3/8
    for j in range(1, 33):
        g += both_sides(j / 8.0)
    g += both_sides(3.25) + both_sides(33 / 128) + both_sides(3 / 8)
    g += linspace(4.0, 200.0, n(197))[1:]       # deep slip: kp underflows double at x ~ 178
    g += logspace(200.0, 1e300, n(30))
    g = sorted(set(float(v) for v in g if v > 0))
    return g


def cross_check(shared_path):
    """Recompute x, f, dfdx at each kp of the shared 25-digit table; return worst digits."""
    worst = (math.inf, None)
    ok = True
    with open(shared_path) as fh:
        rows = [ln.strip() for ln in fh if ln.strip() and not ln.startswith("#")]
    header = rows[0].split(",")
    assert header == ["kp", "x", "f", "dfdx"], header
    for ln in rows[1:]:
        kp_s, x_s, f_s, d_s = ln.split(",")
        kp = mpf(kp_s)
        u = mpmath.log(kp)
        with mpmath.extradps(extra_digits(u) + 20):
            # m from the decimal kp exactly (kp has few digits)
            u = mpmath.log(mpf(kp_s))
        xu, _, _, _ = x_of_u(u)
        vals = dict(x=xu, f=f_of_u(u), dfdx=16 * mpf(kp_s) ** 3 / 3)
        for name, ref_s in (("x", x_s), ("f", f_s), ("dfdx", d_s)):
            ref = mpf(ref_s)
            rel = abs(vals[name] - ref) / abs(ref)
            digits = float(-mpmath.log10(rel)) if rel > 0 else 99.0
            if digits < worst[0]:
                worst = (digits, "kp=%s %s ours=%s shared=%s" % (kp_s, name, mpmath.nstr(vals[name], 28), ref_s))
            if digits < CROSS_DIGITS:
                ok = False
                print("MISMATCH kp=%s %s: %.1f digits" % (kp_s, name, digits), file=sys.stderr)
    return ok, worst, len(rows) - 1


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(root, "data", "reference", "master_curve_mp.csv"))
    ap.add_argument("--shared", default=os.path.join(root, "..", "shared", "reference", "master_curve.csv"))
    ap.add_argument("--quick", action="store_true", help="a coarse grid, for testing the script")
    args = ap.parse_args()
    mp.dps = BASE_DPS

    ok, worst, nrows = cross_check(args.shared)
    print("cross-check against %s: %d rows, worst agreement %.1f digits (%s)"
          % (args.shared, nrows, worst[0], worst[1]))
    if not ok:
        print("cross-check FAILED (need >= %d digits)" % CROSS_DIGITS, file=sys.stderr)
        return 1

    grid = [0.0] + make_grid(args.quick)
    lines = []
    for i, x in enumerate(grid):
        p = point_zero() if x == 0 else point(x)
        lines.append(",".join([repr(x), fmt(p["f"]), fmt(p["dfdx"]), fmt(p["d2fdx2"]),
                               fmt(p["kp"]), fmt(p["cond"])]))
        if i % 250 == 0:
            print("  %d/%d x=%r" % (i, len(grid), x), flush=True)

    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    tmp = args.out + ".tmp"
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(tmp, "w") as fh:
        fh.write("# Torsion master curve, high-precision reference. Do not edit: regenerate.\n")
        fh.write("# generator: scripts/gen_master_reference.py (Newton for kp on mpmath ellipk - ellipe,"
                 " f by tanh-sinh quadrature of (4/pi) t^2 E(1 - t^2) on [kp, 1])\n")
        fh.write("# mpmath %s, python %s, mp.dps %d (raised locally against cancellation), %d digits written\n"
                 % (mpmath.__version__, sys.version.split()[0], BASE_DPS, OUT_DIGITS))
        fh.write("# date %s; cross-checked against ../shared/reference/master_curve.csv: worst %.1f digits\n"
                 % (now, worst[0]))
        fh.write("# x is an exact double (shortest repr: parse it as double); x = G a^2 beta/(mu P),"
                 " f = M_e/(mu P a), dfdx = (16/3) kp^3, d2fdx2 = -(64 pi/3) kp^3/E(k),"
                 " kp = c/a, cond_stiffness = 4 pi x/E(k). |values| < 1e-5000 are written as 0.\n")
        fh.write("x,f,dfdx,d2fdx2,kp,cond_stiffness\n")
        fh.write("\n".join(lines) + "\n")
    os.replace(tmp, args.out)
    print("wrote %s: %d rows" % (args.out, len(lines)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
