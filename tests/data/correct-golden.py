#!/usr/bin/env python3
"""Recomputes the golden outputs of tests/cli/extrap_correct_golden.sh from the
fixtures, independently of the C++ code:

  extrap-f0.1.temps extrap-f0.2.temps extrap-f0.4.temps -> extrap-golden.teff
  extrap-golden.teff + correct-flow.tsv                  -> correct-golden.t0

The fit uses the closed-form weighted least-squares formulas, with the
errors taken at the fitted line (sigma_i * line(f_i) / T_i, iterated to the
fixed point: docs/analysis.md); S's error is
propagated with central finite differences (not the analytic derivatives of
lib/correction.cpp); the coefficient-of-variation errors with an explicit
delete-one-cell jackknife. Run from tests/data: python3 correct-golden.py
"""
import math

NAN = float("nan")
C12 = 1 + math.sqrt(2)


def read(path):
    header, rows, cols = [], [], None
    for line in open(path):
        line = line.rstrip("\n")
        if line.startswith("#"):
            if cols is None and not line.startswith("# vibrotemp-"):
                header.append(line)
            continue
        if cols is None:
            cols = line.split("\t")
        else:
            rows.append(dict(zip(cols, line.split("\t"))))
    return header, rows


def fmt(x):
    if isinstance(x, int):
        return str(x)
    if math.isnan(x):
        return "nan"
    s = repr(x)
    return s[:-2] if s.endswith(".0") else s


def chi2_q(chi2, dof):
    if dof == 1:
        return math.erfc(math.sqrt(chi2 / 2))
    if dof == 2:
        return math.exp(-chi2 / 2)
    raise ValueError("this script only knows dof 1 and 2")


def fit(points):
    """points: (f, T, sigma); weighted least squares with the errors taken at the line."""
    a, ea, b, eb, chi2 = fit_plain(points)
    for _ in range(50):
        if any(a + b * f <= 0 for f, T, s in points):
            break
        at_line = [(f, T, s * (a + b * f) / T) for f, T, s in points]
        a0, b0 = a, b
        a, ea, b, eb, chi2 = fit_plain(at_line)
        if abs(a - a0) <= 1e-12 * abs(a) and abs(b - b0) <= 1e-12 * (abs(b) + abs(a)):
            break
    return a, ea, b, eb, chi2


def fit_plain(points):
    """points: (f, T, sigma); the closed-form weighted least squares."""
    S = sum(1 / s**2 for f, T, s in points)
    Sx = sum(f / s**2 for f, T, s in points)
    Sy = sum(T / s**2 for f, T, s in points)
    Sxx = sum(f * f / s**2 for f, T, s in points)
    Sxy = sum(f * T / s**2 for f, T, s in points)
    D = S * Sxx - Sx * Sx
    a, b = (Sxx * Sy - Sx * Sxy) / D, (S * Sxy - Sx * Sy) / D
    chi2 = sum(((T - a - b * f) / s) ** 2 for f, T, s in points)
    return a, math.sqrt(Sxx / D), b, math.sqrt(S / D), chi2


# ---- extrap ----
temps = ["extrap-f0.1.temps", "extrap-f0.2.temps", "extrap-f0.4.temps"]
header0, _ = read(temps[0])
cells = {}
for path in temps:
    for r in read(path)[1]:
        cells.setdefault((int(r["j"]), int(r["i"])), []).append(r)
teff = {}
out = ["# vibrotemp-teff 1"] + header0
out += ["# extrap.max_rel_error 0.5", "# extrap.min_p_value 0.001", "# extrap.drop_flagged 0", "# extrap.weights line"]
out.append("\t".join("i j Teff Teff_err slope slope_err chi2_dof n flag".split()))
for (j, i) in sorted(cells):
    pts = [(float(r["f"]), float(r["T"]), float(r["T_err"])) for r in cells[(j, i)]
           if r["flag"] == "ok" and r["T"] != "nan"]
    if len({f for f, _, _ in pts}) < 2:
        row = [NAN] * 5 + [len(pts), "too_few_forces"]
    else:
        a, ae, b, be, chi2 = fit(pts)
        dof = len(pts) - 2
        flag = "ok"
        if a <= 0:
            flag = "nonpositive_teff"
        elif ae > 0.5 * a:
            flag = "large_error"
        elif dof > 0 and chi2_q(chi2, dof) < 1e-3:
            flag = "poor_fit"
        row = [a, ae, b, be, chi2 / dof if dof else NAN, len(pts), flag]
    teff[(i, j)] = row
    out.append("\t".join([str(i), str(j)] + [fmt(x) if not isinstance(x, str) else x for x in row]))
open("extrap-golden.teff", "w").write("\n".join(out) + "\n")

# ---- correct ----
_, flow_rows = read("correct-flow.tsv")
flow = {(int(r["i"]), int(r["j"])): r for r in flow_rows}


def usable(c):
    r = flow.get(c)
    return r is not None and r["flag"] == "ok"


def S_of(J):
    """J: {cell: (Jx, Jy)} of the centre (key 'c') and the 8 neighbours (0..7)."""
    cx, cy = J["c"]
    n = math.hypot(cx, cy)
    ex, ey = -cy / n, cx / n
    return -sum((J[k][0] * ex + J[k][1] * ey) / math.hypot(*J[k]) for k in range(8))


offsets = [(-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1)]
t0_rows = []
for (j, i) in sorted((j, i) for (i, j) in teff):
    Teff, Teff_err, *_, tflag = teff[(i, j)]
    S = S_err = denom = T0 = T0_err = NAN
    nbs = [(i + di, j + dj) for di, dj in offsets]
    if not usable((i, j)):
        fflag = flow[(i, j)]["flag"]
    elif not all(usable(c) for c in nbs):
        fflag = "neighbour_missing"
    else:
        fflag = ""
        keys = ["c"] + list(range(8))
        cellof = dict(zip(keys, [(i, j)] + nbs))
        J = {k: (float(flow[c]["Jx"]), float(flow[c]["Jy"])) for k, c in cellof.items()}
        S = S_of(J)
        var, h = 0.0, 1e-6
        for k, c in cellof.items():
            for comp, err in ((0, float(flow[c]["Jx_err"])), (1, float(flow[c]["Jy_err"]))):
                plus, minus = dict(J), dict(J)
                plus[k] = tuple(v + (h if q == comp else 0) for q, v in enumerate(J[k]))
                minus[k] = tuple(v - (h if q == comp else 0) for q, v in enumerate(J[k]))
                var += ((S_of(plus) - S_of(minus)) / (2 * h) * err) ** 2
        S_err = math.sqrt(var)
        denom = 1 + S
    if math.isnan(Teff):
        flag = tflag
    elif fflag:
        flag = fflag
    elif abs(denom) <= 3 * S_err or abs(denom) < 1e-9:
        flag = "unstable_denominator"
    else:
        T0 = Teff * C12 / denom
        T0_err = math.hypot(C12 * Teff_err / denom, T0 * S_err / denom)
        flag = "negative_denominator" if denom < 0 else tflag
    t0_rows.append([i, j, Teff, Teff_err, S, denom, T0, T0_err, flag, S_err])


def spread(x, e):
    n = len(x)
    mean = sum(x) / n
    sd = lambda v, m: math.sqrt(sum((a - m) ** 2 for a in v) / (len(v) - 1))
    s = sd(x, mean)
    cv = s / abs(mean)
    dele = []
    for k in range(n):
        v = x[:k] + x[k + 1:]
        m = sum(v) / len(v)
        dele.append(sd(v, m) / abs(m))
    bar = sum(dele) / n
    cv_err = math.sqrt((n - 1) / n * sum((c - bar) ** 2 for c in dele))
    w = [1 / a**2 for a in e]
    xw = sum(wi * xi for wi, xi in zip(w, x)) / sum(w)
    chi2 = sum(wi * (xi - xw) ** 2 for wi, xi in zip(w, x))
    return [mean, s / math.sqrt(n), cv, cv_err, chi2 / (n - 1)]


used = [r for r in t0_rows if r[8] == "ok"]
theader, _ = read("extrap-golden.teff")
out = ["# vibrotemp-t0 1"] + theader + ["# correct.min_denom_sigmas 3"]
out.append("\t".join("i j Teff Teff_err S denom T0 T0_err flag S_err".split()))
for r in t0_rows:
    out.append("\t".join(x if isinstance(x, str) else fmt(x) for x in r))
out.append(f"# summary.cells_used {len(used)}")
for name, v, e in (("Teff", 2, 3), ("T0", 6, 7)):
    vals = spread([r[v] for r in used], [r[e] for r in used])
    for key, val in zip(["mean", "mean_err", "cv", "cv_err", "chi2_dof"], vals):
        out.append(f"# summary.{name}_{key} {fmt(val)}")
out.append("# summary.flag " + ("ok" if len(used) >= 3 else "too_few_cells"))
open("correct-golden.t0", "w").write("\n".join(out) + "\n")
