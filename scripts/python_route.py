#!/usr/bin/python3
"""The route a scientist would take without twistfit: the same torsion model and fit in Python
with SciPy and lmfit (issue 13), measured against twistfit on the same files.

Model (../shared/docs/model.md): M = mu P a f(x) + eta omega a^3 f'(x), x = G a^2 (beta - beta_0)/(mu P),
f' = (16/3) kp^3, on a virgin loading branch (the files here are loading curves from rest).
Two ways to get f(x) and kp(x):
  literal   -- the paper's formulas per point: brentq for the modulus k in x = 3/(4 pi)(K(k) - E(k))
               (seed Eq. 10, scipy ellipk/ellipe of m = k^2) on the bracket [0, 1 - 1e-14], then
               f = (4/pi) int_kp^1 t^2 E(sqrt(1 - t^2)) dt by scipy quad (Eq. 12's integral form).
               Fails on purpose where the paper's route does: for x above x(1 - 1e-14) = 3.86 the
               bracket holds no root (k -> 1 is where K(k) of the modulus loses its digits).
  tabulated -- an interpolated master curve: nodes in kp, x(kp) from ellipkm1(kp^2) (the
               complementary parameter: accurate near full slip), f by quad, a cubic spline
               f(x) and its derivative. The naive table takes kp down to 1e-300; below 1.5e-154
               kp^2 is subnormal (K loses digits: 1.6e-5 relative at kp = 1e-161) and below 2.2e-162
               it underflows to 0, ellipkm1(0) = K = inf and the table's x is inf:
               `naive_table_report` shows it. The table used stops at kp = 1e-150 (x = 82) and holds f = 3 pi/16,
               f' = 0 beyond its last node (the plateau is reached to double precision by x = 3.3).
Fit: lmfit.minimize (MINPACK Levenberg-Marquardt, numeric Jacobian) for mu, G, eta with a fixed,
bounds as twistfit's defaults, starts from the data as a scientist would take them (the plateau
for mu, the initial slope for G, eta = 1000 Pa.s); Wald 95 % intervals from lmfit's stderr
(covariance scaled by the reduced chi-square) and Student t.

Subcommands (all SI):
  make-files OUTDIR TWISTFIT          the comparison files and the batch directories (truth from
                                      `twistfit predict --evaluator exact`, seeded noise)
  fit FILE [--route R] [--a A]        one fit, JSON on stdout (for whole-process timing)
  loop DIR [--route R]                every .csv below DIR in one process; JSON summary
  compare OUTDIR TWISTFIT             part 2 of issue 13: every route on the comparison files
  self-test                           the regression checks (tests/scripts: a few seconds)
"""
import json
import math
import os
import random
import statistics
import subprocess
import sys
import time

import numpy as np
import scipy.special as sp
from scipy import integrate, optimize, interpolate, stats
import lmfit

PI = math.pi
PLATEAU = 3 * PI / 16
TRUTH = dict(mu=0.27, G=3.42e6, eta=6658.0, a=5e-3, P=20.05)
K_MAX_LITERAL = 1 - 1e-14   # the literal route's bracket end in the modulus k
KP_MIN_TABLE = 1e-150       # the table's last node (kp^2 = 1e-300 is still normal)


class RouteError(RuntimeError):
    """A route cannot evaluate the model where the fit needs it (the message says where and why)."""


# ---- the literal route ------------------------------------------------------------------------
def x_of_k(k):
    m = k * k
    return 3 / (4 * PI) * (sp.ellipk(m) - sp.ellipe(m))


X_MAX_LITERAL = x_of_k(K_MAX_LITERAL)


def f_of_kp(kp):
    val, _ = integrate.quad(lambda t: t * t * sp.ellipe(1 - t * t), kp, 1, epsabs=1e-14, epsrel=1e-12)
    return 4 / PI * val


def literal_point(x):
    """(f, kp) at x by root finding and quadrature; RouteError beyond the bracket."""
    if x <= 0:
        return 0.0, 1.0
    try:
        k = optimize.brentq(lambda k: x_of_k(k) - x, 0.0, K_MAX_LITERAL, xtol=1e-15, rtol=8.9e-16)
    except ValueError as e:
        raise RouteError(f"literal route: no root of x(k) = {x:.6g} on k in [0, 1 - 1e-14] "
                         f"(x(k) <= {X_MAX_LITERAL:.4f} there): {e}") from None
    kp = math.sqrt((1 - k) * (1 + k))
    return f_of_kp(kp), kp


def literal_curve(x):
    out = [literal_point(float(v)) for v in x]
    f = np.array([o[0] for o in out])
    kp = np.array([o[1] for o in out])
    return f, 16 / 3 * kp ** 3


# ---- the tabulated route ----------------------------------------------------------------------
def table_nodes(kp_min):
    # Dense near full stick (kp -> 1, x -> 0) and through the bend; log-spaced towards full slip.
    theta = np.linspace(0, PI / 2, 1201)[:-1]
    kp = np.concatenate([np.cos(theta), np.logspace(math.log10(0.999 * math.cos(theta[-1])), math.log10(kp_min), 240)])
    kp = kp[kp >= kp_min]
    m1 = kp * kp  # the complementary parameter 1 - m
    x = 3 / (4 * PI) * (sp.ellipkm1(m1) - sp.ellipe(1 - m1))
    x[0] = 0.0
    return kp, x


def naive_table_report():
    """The table taken down to kp = 1e-300: where kp^2 underflows, K = ellipkm1(0) = inf."""
    kp, x = table_nodes(1e-300)
    bad = ~np.isfinite(x)
    sub = (kp * kp > 0) & (kp * kp < np.finfo(float).tiny)
    return dict(nodes=int(kp.size), infinite_x=int(bad.sum()), subnormal_kp2=int(sub.sum()),
                largest_kp_with_inf=float(kp[bad].max()) if bad.any() else None)


class Table:
    def __init__(self, kp_min=KP_MIN_TABLE):
        kp, x = table_nodes(kp_min)
        if not np.all(np.isfinite(x)):
            raise RouteError(f"tabulated route: x(kp) is not finite at {int((~np.isfinite(x)).sum())} nodes "
                             f"(kp^2 underflows below 1e-154: K = ellipkm1(0) = inf)")
        f = np.empty_like(kp)
        f[0] = 0.0
        # f(kp_i) = f(kp_{i-1}) + (4/pi) int_{kp_i}^{kp_{i-1}}: one short quadrature per node.
        for i in range(1, kp.size):
            f[i] = f[i - 1] + 4 / PI * integrate.quad(lambda t: t * t * sp.ellipe(1 - t * t), kp[i], kp[i - 1],
                                                     epsabs=1e-16, epsrel=1e-13)[0]
        self.x_max = float(x[-1])
        self.f_spline = interpolate.CubicSpline(x, f)
        self.kp_spline = interpolate.PchipInterpolator(x, kp)

    def curve(self, x):
        x = np.asarray(x, dtype=float)
        inside = x <= self.x_max
        xi = np.clip(x, 0, self.x_max)
        f = np.where(inside, self.f_spline(xi), PLATEAU)
        kp = np.where(inside, self.kp_spline(xi), 0.0)
        return f, 16 / 3 * kp ** 3


# ---- data and fit -----------------------------------------------------------------------------
def read_csv(path):
    """The files of make-files (twistfit convert's columns)."""
    d = np.loadtxt(path, delimiter=",", skiprows=1, usecols=(1, 2, 3, 4, 5), ndmin=2)
    return dict(t=d[:, 0], beta=d[:, 1], omega=d[:, 2], M=d[:, 3], P=d[:, 4])


def start_values(d, a):
    P = float(np.mean(d["P"]))
    mu0 = 16 * float(np.max(d["M"])) / (3 * PI * P * a)
    k = max(3, d["beta"].size // 20)
    slope = np.polyfit(d["beta"][:k] - d["beta"][0], d["M"][:k], 1)[0]
    G0 = max(3 * slope / (16 * a ** 3), 1e3)
    return mu0, G0, 1000.0


def fit_file(path, route, a=5e-3, table=None):
    d = read_csv(path)
    curve = table.curve if route == "tabulated" else literal_curve
    beta0 = d["beta"][0]

    def model(p):
        mu, G, eta = p["mu"].value, p["G"].value, p["eta"].value
        x = G * a * a * (d["beta"] - beta0) / (mu * d["P"])
        f, df = curve(x)
        return mu * d["P"] * a * f + eta * d["omega"] * a ** 3 * df

    mu0, G0, eta0 = start_values(d, a)
    params = lmfit.Parameters()
    params.add("mu", value=mu0, min=1e-3, max=5)
    params.add("G", value=G0, min=1e2, max=1e11)
    params.add("eta", value=eta0, min=0, max=1e9)
    t0 = time.perf_counter()
    res = lmfit.minimize(lambda p: model(p) - d["M"], params, method="leastsq")
    elapsed = time.perf_counter() - t0
    out = dict(file=os.path.basename(path), route=route, seconds=elapsed, nfev=res.nfev, success=bool(res.success),
               n=int(d["M"].size), message=str(res.message))
    tq = stats.t.ppf(0.975, res.nfree) if res.nfree > 0 else float("nan")
    for name in ("mu", "G", "eta"):
        p = res.params[name]
        se = p.stderr
        out[name] = p.value
        out[name + "_lo"] = p.value - tq * se if se is not None else None
        out[name + "_hi"] = p.value + tq * se if se is not None else None
    return out


def safe_fit(path, route, table=None):
    try:
        return fit_file(path, route, table=table)
    except RouteError as e:
        return dict(file=os.path.basename(path), route=route, error=str(e))


# ---- files ------------------------------------------------------------------------------------
def predict(twistfit, betas):
    """Elastic moment and stiffness of the exact evaluator (M = M_e + (eta omega / G) S_e)."""
    tp = dict(TRUTH)
    out = subprocess.run([twistfit, "predict", "--evaluator", "exact", "--omega", "0", "--mu", repr(tp["mu"]),
                          "--G", repr(tp["G"]), "--eta", repr(tp["eta"]), "--a", repr(tp["a"]), "--P", repr(tp["P"]),
                          "--beta-list", ",".join(repr(float(b)) for b in betas)],
                         check=True, capture_output=True, text=True).stdout.splitlines()
    hdr = out[0].split(",")
    rows = np.array([[float(v) for v in r.split(",")] for r in out[1:]])
    return rows[:, hdr.index("torque_elastic_Nm")], rows[:, hdr.index("stiffness_Nm_per_rad")]


SCENES = {  # name: (kind, points, beta_max or amplitude [rad], rate [rad/s] or frequency [Hz])
    "ramp_250": ("ramp", 250, 0.3, 0.05),
    "ramp_1000": ("ramp", 1000, 0.3, 0.05),
    "osc_1000": ("osc", 1000, 0.3, 1.0),
    "ramp_stick_1000": ("ramp", 1000, 0.18, 0.05),  # x_max 2.9: below the literal route's limit
}


def history(kind, n, amp, rate):
    if kind == "ramp":
        beta = np.linspace(0, amp, n)
        return beta / rate, beta, np.full(n, rate)
    t = np.linspace(0, 0.25 / rate, n)
    w = 2 * PI * rate
    return t, amp * np.sin(w * t), amp * w * np.cos(w * t)


def write_file(path, t, beta, omega, Me, Se, noise_frac, seed):
    rng = random.Random(seed)
    sigma = noise_frac * PLATEAU * TRUTH["mu"] * TRUTH["P"] * TRUTH["a"]
    M = Me + TRUTH["eta"] * omega / TRUTH["G"] * Se
    lines = ["step,time_s,angle_rad,angular_velocity_rad_s,torque_Nm,normal_force_N"]
    for i in range(beta.size):
        lines.append("1,%r,%r,%r,%r,%r" % (float(t[i]), float(beta[i]), float(omega[i]),
                                           float(M[i]) + rng.gauss(0, sigma), TRUTH["P"]))
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, path)


def make_files(outdir, twistfit):
    os.makedirs(os.path.join(outdir, "compare"), exist_ok=True)
    for name, (kind, n, amp, rate) in SCENES.items():
        t, beta, omega = history(kind, n, amp, rate)
        Me, Se = predict(twistfit, beta)
        write_file(os.path.join(outdir, "compare", name + ".csv"), t, beta, omega, Me, Se, 0.02, hash(name) % 1000)
    t, beta, omega = history("ramp", 1000, 0.3, 0.05)
    Me, Se = predict(twistfit, beta)
    for count in (200, 1000):
        d = os.path.join(outdir, "batch%d" % count)
        os.makedirs(d, exist_ok=True)
        for i in range(count):
            write_file(os.path.join(d, "s%04d.csv" % i), t, beta, omega, Me, Se, 0.02, 1000 + i)


# ---- compare ----------------------------------------------------------------------------------
def run_timed(cmd, repeats):
    walls = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True)
        walls.append(time.perf_counter() - t0)
    return statistics.median(walls), p


def twistfit_fit(twistfit, path, repeats=5):
    wall, p = run_timed([twistfit, "fit", path, "--a", "5mm", "--model", "viscoelastic", "--json", "-"], repeats)
    j = json.loads(p.stdout)
    out = dict(file=os.path.basename(path), route="twistfit", status=j["status"], process_s=wall)
    for q in j["parameters"]:
        if q["name"] in ("mu", "G", "eta"):
            out[q["name"]] = q["value"]
            ci = q.get("ci95") or [None, None]
            out[q["name"] + "_lo"], out[q["name"] + "_hi"] = ci[0], ci[1]
    return out


def twistfit_in_process(twistfit, path, copies=40):
    """Per-fit time inside one twistfit process: a batch of `copies` links to one file, --jobs 1."""
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        src = os.path.join(d, "in")
        os.makedirs(src)
        for i in range(copies):
            os.symlink(os.path.abspath(path), os.path.join(src, "c%03d.csv" % i))
        one, _ = run_timed([twistfit, "batch", os.path.join(src, "c000.csv"), "--out", os.path.join(d, "o1"),
                            "--a", "5mm", "--jobs", "1", "--no-plots"], 1)
        wall, p = run_timed([twistfit, "batch", src, "--out", os.path.join(d, "o"), "--a", "5mm", "--jobs", "1",
                             "--no-plots"], 1)
    return wall / copies


def compare(outdir, twistfit):
    files = [os.path.join(outdir, "compare", n + ".csv") for n in SCENES]
    t0 = time.perf_counter()
    table = Table()
    table_s = time.perf_counter() - t0
    rows = []
    for path in files:
        tw = twistfit_fit(twistfit, path)
        rows.append(tw)
        for route in ("tabulated", "literal"):
            r = safe_fit(path, route, table)
            if route == "tabulated" and "error" not in r:  # the in-process median of 3
                r["seconds"] = statistics.median([r["seconds"]] + [fit_file(path, route, table=table)["seconds"]
                                                                   for _ in range(2)])
            wall, p = run_timed([sys.executable, os.path.abspath(__file__), "fit", path, "--route", route], 1)
            r["process_s"] = wall
            rows.append(r)
        print("python_route: %s done" % os.path.basename(path), file=sys.stderr)
    in_proc = twistfit_in_process(twistfit, files[1])
    return dict(rows=rows, table_build_s=table_s, naive_table=naive_table_report(), x_max_literal=X_MAX_LITERAL,
                twistfit_in_process_s=in_proc, twistfit_in_process_file=os.path.basename(files[1]))


def loop(directory, route):
    table = Table() if route == "tabulated" else None
    t0 = time.perf_counter()
    n = ok = 0
    for name in sorted(os.listdir(directory)):
        if name.endswith(".csv"):
            r = safe_fit(os.path.join(directory, name), route, table)
            n += 1
            ok += "error" not in r and r["success"]
    return dict(files=n, succeeded=ok, seconds=time.perf_counter() - t0)


# ---- self-test: the failures of this route, pinned (tests/scripts/CMakeLists.txt) ----------------
def self_test():
    failures = []

    def check(cond, what):
        if not cond:
            failures.append(what)
    # 1. the literal route gives up beyond x(1 - 1e-14) = 3.86, with a clear error.
    check(abs(X_MAX_LITERAL - 3.86) < 0.01, "literal route's limit x = %.4f, expected 3.86" % X_MAX_LITERAL)
    try:
        literal_point(3.9)
        failures.append("literal route at x = 3.9 did not fail")
    except RouteError as e:
        check("no root" in str(e) and "3.9" in str(e), "unclear literal-route error: %s" % e)
    # 2. the naive table: K = inf where kp^2 underflows (kp < 1e-154), and the table refuses it.
    rep = naive_table_report()
    check(rep["infinite_x"] > 0 and rep["largest_kp_with_inf"] < 1.5e-154, "naive table report %s" % rep)
    try:
        Table(kp_min=1e-300)
        failures.append("a table with x = inf nodes was accepted")
    except RouteError as e:
        check("underflows" in str(e), "unclear table error: %s" % e)
    # 3. both routes against the 25-digit reference (../shared/reference/master_curve.csv), where
    #    they work: the literal route to 1e-9, the table to 1e-9 (relative in f; measured 1.3e-10
    #    and 1.2e-14); and the literal route's cancellation near full stick (K - E by subtraction:
    #    2e-5 relative at x = 3.75e-13), which the fits here never reach (first x ~ 0.005).
    shared = os.environ.get("TWISTFIT_SHARED_DIR",
                            os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared"))
    ref = os.path.join(shared, "reference", "master_curve.csv")
    if not os.path.exists(ref):
        print("FAIL: missing shared test data: the 25-digit master-curve table at %s "
              "(TWISTFIT_SHARED_DIR)" % ref, file=sys.stderr)
        return 1
    rows = [r.split(",") for r in open(ref) if r[0].isdigit()]
    xs = np.array([float(r[1]) for r in rows])
    fs = np.array([float(r[2]) for r in rows])
    table = Table()
    ft, _ = table.curve(xs)
    sel = (xs > 1e-3) & (xs < 50)
    check(np.max(np.abs(ft[sel] / fs[sel] - 1)) < 1e-9, "table error %.3g" % np.max(np.abs(ft[sel] / fs[sel] - 1)))
    some = [i for i in np.nonzero((xs > 1e-3) & (xs < 3.8))[0][::max(1, int(sel.sum()) // 15)]]
    fl, _ = literal_curve(xs[some])
    check(np.max(np.abs(fl / fs[some] - 1)) < 1e-9, "literal error %.3g" % np.max(np.abs(fl / fs[some] - 1)))
    near_stick = [i for i in range(xs.size) if 1e-13 < xs[i] < 1e-12]
    fl, _ = literal_curve(xs[near_stick])
    check(np.max(np.abs(fl / fs[near_stick] - 1)) > 1e-6, "literal route near full stick no longer cancels?")
    for f in failures:
        print("FAIL:", f, file=sys.stderr)
    print("python_route self-test: %d checks failed" % len(failures), file=sys.stderr)
    return 1 if failures else 0


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    cmd, rest = argv[1], argv[2:]
    route = "tabulated"
    if "--route" in rest:
        route = rest[rest.index("--route") + 1]
    if cmd == "self-test":
        return self_test()
    if cmd == "make-files":
        make_files(rest[0], rest[1])
        return 0
    if cmd == "fit":
        r = safe_fit(rest[0], route, Table() if route == "tabulated" else None)
        print(json.dumps(r))
        return 0 if "error" not in r else 1
    if cmd == "loop":
        print(json.dumps(loop(rest[0], route)))
        return 0
    if cmd == "compare":
        print(json.dumps(compare(rest[0], rest[1]), indent=1))
        return 0
    print("python_route.py: unknown command %r\n%s" % (cmd, __doc__), file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
