#!/usr/bin/python3
"""Extrapolate E_avg/k_N and nu_avg of a `linkfem sweep` N series to N -> infinity.

  scripts/extrapolate_n.py SWEEP.csv [more.csv ...] [--out-dir docs/figures] [--json FIT.json] [--no-plot]

Per (I_R, k_S/k_N) the rows (one per packing seed) are fitted with the finite-size model

    X(N) = X_inf + a N^(-alpha)                                   (bias of a periodic cell)

by weighted least squares, each row weighted by the seed scatter s(N) = s0 N^(-1/2) (a random
packing averages ~N independent links), s0 pooled over the N with several seeds; the exponent
beta of s(N) = s0 N^(-beta) fitted to the per-N sample standard deviations is reported as the
check of that choice. Fits: alpha = 1 fixed (linear in 1/N), alpha = 1/2 fixed, and alpha free
(profile chi^2 over a grid of alpha, each point a linear WLS). The error of X_inf is the larger
of the parameter standard error (covariance scaled by the reduced chi^2 when that exceeds 1)
and a bootstrap over seeds (packings resampled with replacement within each N).

The anisotropy measures (29)-(32) are fitted as a power law mean(N) = c N^slope on log-log.

Writes OUT_DIR/convergence_n.csv (the sweep rows, as read) and OUT_DIR/convergence_n.png,
prints a table, and with --json writes the fitted numbers (used by the tests)."""
import argparse
import csv
import json
import math
import os
import sys
from collections import defaultdict

import numpy as np

QUANTS = {"E": ("E_avg / k_N", lambda r: r["E_avg"] / r["kn"]), "nu": ("nu_avg", lambda r: r["nu_avg"])}
ANISO = {"dE": "dE/E (29)", "dnu": "dnu/nu (30)", "dG": "dG/G (31)", "delta": "Delta/E (32)"}
ALPHAS = np.linspace(0.05, 3.0, 296)  # profile grid for the free exponent
N_BOOT = 2000


def read(paths):
    header, raw = None, []
    for p in paths:
        with open(p) as f:
            rd = csv.reader(f)
            h = next(rd)
            if header is None:
                header = h
            elif h != header:
                sys.exit(f"extrapolate_n: {p} has other columns than {paths[0]}")
            raw += [line for line in rd if line]
    rows = []
    for line in raw:
        r = {}
        for k, v in zip(header, line):
            try:
                r[k] = float(v)
            except ValueError:
                r[k] = v
        rows.append(r)
    return header, raw, rows


def scatter_model(n, y):
    """s(N) = s0 N^-beta from the per-N sample std, log-log fit weighted by the degrees of freedom.
    Returns (s0, beta, beta_stderr) or None with fewer than two N of several seeds."""
    per = []
    for v in np.unique(n):
        s = y[n == v]
        if len(s) >= 2 and np.std(s, ddof=1) > 0:
            per.append((v, np.std(s, ddof=1), len(s)))
    if len(per) < 2:
        return None
    ln = np.log([p[0] for p in per])
    ls = np.log([p[1] for p in per])
    w = np.array([p[2] - 1 for p in per], float)
    A = np.stack([np.ones_like(ln), ln], 1)
    cov = np.linalg.inv(A.T @ (A * w[:, None]))
    c = cov @ A.T @ (w * ls)
    res = ls - A @ c
    # The log of a sample std with k dof has variance ~ 1/(2k): that is the absolute scale.
    chi2 = float(np.sum(2 * w * res**2))
    dof = max(len(per) - 2, 1)
    se = math.sqrt(cov[1, 1] / 2 * max(1.0, chi2 / dof))
    return math.exp(c[0]), -c[1], se


def pooled_s0(n, y):
    """s0 of s(N) = s0 N^-1/2 from the within-N deviations of all N with two seeds or more."""
    ss, dof = 0.0, 0
    for v in np.unique(n):
        s = y[n == v]
        if len(s) >= 2:
            ss += float(np.sum((s - s.mean()) ** 2)) * v
            dof += len(s) - 1
    if dof and ss > 0:
        return math.sqrt(ss / dof)
    return max(float(np.std(y)), 1e-300) * math.sqrt(float(np.mean(n)))


def profile(n, Y, w, alphas):
    """Weighted linear fits Y = b + a N^-alpha for every alpha and every sample (rows of Y).
    Returns b, a and chi^2, each of shape (samples, alphas)."""
    z = n[None, :] ** (-alphas[:, None])  # K x M
    Sw = w.sum()
    Sz = z @ w
    Szz = (z * z) @ w
    Sy = Y @ w
    Syy = (Y * Y) @ w
    Szy = Y @ (z * w).T  # B x K
    det = Sw * Szz - Sz**2
    a = (Sw * Szy - Sz[None, :] * Sy[:, None]) / det[None, :]
    b = (Sy[:, None] - a * Sz[None, :]) / Sw
    chi2 = (Syy[:, None] - 2 * b * Sy[:, None] - 2 * a * Szy + b * b * Sw + 2 * a * b * Sz[None, :]
            + a * a * Szz[None, :])
    return b, a, np.maximum(chi2, 0.0)


def fit_fixed(n, y, sig, alpha):
    A = np.stack([np.ones_like(n), n ** (-alpha)], 1)
    w = 1 / sig**2
    cov = np.linalg.inv(A.T @ (A * w[:, None]))
    p = cov @ A.T @ (w * y)
    chi2 = float(np.sum(w * (y - A @ p) ** 2))
    dof = len(y) - 2
    scale = max(1.0, chi2 / dof) if dof > 0 else 1.0
    return {"alpha": alpha, "X_inf": float(p[0]), "X_inf_se": math.sqrt(cov[0, 0] * scale), "a": float(p[1]),
            "a_se": math.sqrt(cov[1, 1] * scale), "chi2": chi2, "dof": dof}


def bootstrap_samples(n, rng, B):
    """Index arrays (B x M): the seeds of each N resampled with replacement."""
    idx = np.empty((B, len(n)), int)
    for v in np.unique(n):
        sel = np.flatnonzero(n == v)
        idx[:, sel] = rng.choice(sel, size=(B, len(sel)), replace=True)
    return idx


def extrapolate(n, y, seed=12345):
    """All fits of one quantity of one (I_R, k_S/k_N) series."""
    out = {"n_rows": int(len(y)), "N_values": sorted(set(int(v) for v in n))}
    s0 = pooled_s0(n, y)
    sig = s0 * n**-0.5
    out["scatter"] = {"s0_half": s0}
    sm = scatter_model(n, y)
    if sm is not None:
        out["scatter"].update({"s0": sm[0], "beta": sm[1], "beta_se": sm[2]})
    w = 1 / sig**2
    out["fixed"] = {str(al): fit_fixed(n, y, sig, al) for al in (1.0, 0.5)}
    # alpha free: minimum of the profile chi^2; interval where chi^2 <= min + scale (one parameter).
    b, a, chi2 = profile(n, y[None, :], w, ALPHAS)
    k = int(np.argmin(chi2[0]))
    dof = len(y) - 3
    scale = max(1.0, chi2[0, k] / dof) if dof > 0 else 1.0
    inside = ALPHAS[chi2[0] <= chi2[0, k] + scale]
    free = {"alpha": float(ALPHAS[k]), "alpha_lo": float(inside.min()), "alpha_hi": float(inside.max()),
            "at_grid_edge": k in (0, len(ALPHAS) - 1), "X_inf": float(b[0, k]), "a": float(a[0, k]),
            "chi2": float(chi2[0, k]), "dof": dof}
    # Bootstrap over seeds: a resample keeps the N of its rows, so the weights are unchanged.
    rng = np.random.default_rng(seed)
    Yb = y[bootstrap_samples(n, rng, N_BOOT)]
    b1, _, _ = profile(n, Yb, w, np.array([1.0]))
    out["fixed"]["1.0"]["X_inf_boot"] = float(np.std(b1[:, 0], ddof=1))
    bb, _, cb = profile(n, Yb, w, ALPHAS)
    kb = np.argmin(cb, axis=1)
    free["X_inf_boot"] = float(np.std(bb[np.arange(N_BOOT), kb], ddof=1))
    free["alpha_boot_p16_p84"] = [float(np.percentile(ALPHAS[kb], 16)), float(np.percentile(ALPHAS[kb], 84))]
    out["free"] = free
    f1 = out["fixed"]["1.0"]
    out["X_inf"] = f1["X_inf"]
    out["X_inf_err"] = max(f1["X_inf_se"], f1["X_inf_boot"])
    out["bias_resolved"] = bool(abs(f1["a"]) > 2 * f1["a_se"])
    return out


def power_law(n, v):
    """mean(N) = c N^slope: log-log least squares of the per-N means (equal weights); slope and stderr."""
    Ns = np.unique(n)
    m = np.array([np.mean(v[n == x]) for x in Ns])
    ok = m > 0
    ln, lm = np.log(Ns[ok]), np.log(m[ok])
    if len(ln) < 3:
        return None
    A = np.stack([np.ones_like(ln), ln], 1)
    c = np.linalg.lstsq(A, lm, rcond=None)[0]
    r = lm - A @ c
    cov = float(r @ r) / (len(ln) - 2) * np.linalg.inv(A.T @ A)
    return {"slope": float(c[1]), "slope_se": math.sqrt(cov[1, 1]), "c": math.exp(c[0])}


def analyse(rows):
    groups = defaultdict(list)
    for r in rows:
        groups[(r["ratio"], r["ksr"])].append(r)
    result = []
    for (ratio, ksr), rs in sorted(groups.items()):
        n = np.array([r["n"] for r in rs], float)
        g = {"ratio": ratio, "ksr": ksr, "table": [], "fits": {}, "aniso": {}}
        g["points"] = {key: [[float(r["n"]), float(f(r))] for r in rs] for key, (_, f) in QUANTS.items()}
        for key, (_, f) in QUANTS.items():
            g["fits"][key] = extrapolate(n, np.array([f(r) for r in rs]))
        if all("analytic_E" in r for r in rs):
            g["fits"]["analytic_E"] = extrapolate(n, np.array([r["analytic_E"] / r["kn"] for r in rs]))
            # The packing's link density (sum A L / V) moves with N too; E over (27) takes it out.
            g["fits"]["E_over_27"] = extrapolate(n, np.array([r["E_avg"] / r["analytic_E"] for r in rs]))
            g["analytic_nu"] = rs[0]["analytic_nu"]
        for key in ANISO:
            if all(key in r for r in rs):
                g["aniso"][key] = power_law(n, np.array([r[key] for r in rs]))
        for v in sorted(set(n)):
            sel = [r for r in rs if r["n"] == v]
            line = {"N": int(v), "seeds": len(sel)}
            for key, (_, f) in QUANTS.items():
                x = np.array([f(r) for r in sel])
                line[key] = float(np.mean(x))
                line[key + "_std"] = float(np.std(x, ddof=1)) if len(x) > 1 else 0.0
            for key in ANISO:
                if key in sel[0]:
                    line[key] = float(np.mean([r[key] for r in sel]))
            if "analytic_E" in sel[0]:
                line["analytic_E"] = float(np.mean([r["analytic_E"] / r["kn"] for r in sel]))
            g["table"].append(line)
        result.append(g)
    return result


def print_report(result):
    for g in result:
        print(f"\nI_R = {g['ratio']:g}, k_S/k_N = {g['ksr']:g}")
        print(f"{'N':>7} {'seeds':>5} {'E/k_N':>9} {'std':>8} {'nu':>8} {'std':>8} {'dE/E':>8} {'dnu/nu':>8}"
              f" {'dG/G':>8} {'D/E':>8} {'(27)':>8}")
        for t in g["table"]:
            print(f"{t['N']:>7} {t['seeds']:>5} {t['E']:9.5f} {t['E_std']:8.5f} {t['nu']:8.5f} {t['nu_std']:8.5f}"
                  f" {t.get('dE', math.nan):8.5f} {t.get('dnu', math.nan):8.5f} {t.get('dG', math.nan):8.5f}"
                  f" {t.get('delta', math.nan):8.5f} {t.get('analytic_E', math.nan):8.5f}")
        for key, fit in g["fits"].items():
            f1, fh, fr, sc = fit["fixed"]["1.0"], fit["fixed"]["0.5"], fit["free"], fit["scatter"]
            print(f"  {key}: X_inf = {fit['X_inf']:.6f} +- {fit['X_inf_err']:.6f} (alpha=1: se {f1['X_inf_se']:.2g},"
                  f" bootstrap {f1['X_inf_boot']:.2g}; a = {f1['a']:.4g} +- {f1['a_se']:.2g},"
                  f" chi2/dof = {f1['chi2']:.2f}/{f1['dof']})")
            print(f"      alpha=1/2: X_inf = {fh['X_inf']:.6f} +- {fh['X_inf_se']:.2g}, chi2/dof = {fh['chi2']:.2f}/"
                  f"{fh['dof']}; alpha free: {fr['alpha']:.2f} [{fr['alpha_lo']:.2f}, {fr['alpha_hi']:.2f}]"
                  f"{' (grid edge)' if fr['at_grid_edge'] else ''}, X_inf = {fr['X_inf']:.6f}"
                  f" (bootstrap {fr['X_inf_boot']:.2g}), chi2/dof = {fr['chi2']:.2f}/{fr['dof']}")
            beta = (f"fitted s0 N^-beta: beta = {sc['beta']:.2f} +- {sc['beta_se']:.2f}" if "beta" in sc else "")
            print(f"      weights s0 N^-1/2, s0 = {sc['s0_half']:.3g}; {beta};"
                  f" bias {'resolved' if fit['bias_resolved'] else 'not resolved (|a| < 2 se)'}")
        for key, pl in g["aniso"].items():
            if pl:
                print(f"  {ANISO[key]}: slope {pl['slope']:.3f} +- {pl['slope_se']:.3f}")


def plot(result, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ng = len(result)
    fig, ax = plt.subplots(2, ng + 1, figsize=(4.3 * (ng + 1), 7.8), squeeze=False)
    allN = [t["N"] for g in result for t in g["table"]]
    nn = np.logspace(np.log10(min(allN) / 1.5), np.log10(max(allN) * 3), 200)
    for col, g in enumerate(result):
        for row, key in enumerate(QUANTS):
            a = ax[row, col]
            N = np.array([t["N"] for t in g["table"]])
            m = np.array([t[key] for t in g["table"]])
            s = np.array([t[key + "_std"] for t in g["table"]])
            fit = g["fits"][key]
            f1, fr = fit["fixed"]["1.0"], fit["free"]
            d = max(4, 1 - int(math.floor(math.log10(fit["X_inf_err"])))) if fit["X_inf_err"] > 0 else 4
            a.axhspan(fit["X_inf"] - fit["X_inf_err"], fit["X_inf"] + fit["X_inf_err"], color="C2", alpha=0.25,
                      label=f"N→∞: {fit['X_inf']:.{d}f} ± {fit['X_inf_err']:.{d}f}")
            pts = np.array(g["points"][key])
            a.plot(pts[:, 0] * 1.04, pts[:, 1], ".", color="0.55", ms=4, label="one packing (seed)")
            a.errorbar(N, m, yerr=s, fmt="o", color="C0", capsize=3, label="mean ± std over seeds")
            a.plot(nn, f1["X_inf"] + f1["a"] / nn, "C3-", label="fit X∞ + a/N")
            a.plot(nn, fr["X_inf"] + fr["a"] * nn ** -fr["alpha"], "C1--", lw=1,
                   label=f"fit X∞ + a N^-α, α = {fr['alpha']:.2f}")
            a.set_xscale("log")
            a.set_xlabel("N")
            a.set_ylabel(QUANTS[key][0])
            a.set_title(f"I_R = {g['ratio']:g}, k_S/k_N = {g['ksr']:g}", fontsize=10)
            a.legend(fontsize=7)
            a.grid(alpha=0.3)
    for row, keys in enumerate((("dE", "dG"), ("dnu", "delta"))):
        a = ax[row, ng]
        have = [k for k in keys if k in result[0]["table"][0]]
        for gi, g in enumerate(result):
            N = np.array([t["N"] for t in g["table"]])
            for ki, key in enumerate(have):
                m = np.array([t[key] for t in g["table"]])
                pl = g["aniso"].get(key)
                lab = f"{ANISO[key]}, I_R={g['ratio']:g}, ks/kn={g['ksr']:g}" + (f": slope {pl['slope']:.2f}" if pl else "")
                a.plot(N, m, ["o-", "s--"][ki], color=f"C{gi}", label=lab, ms=4)
        if have:
            ref = max(t[have[0]] for g in result for t in g["table"])
            a.plot(nn, ref * (nn / nn[0]) ** -0.5, "k:", label="∝ N^-1/2")
        a.set_xscale("log")
        a.set_yscale("log")
        a.set_xlabel("N")
        a.set_ylabel("anisotropy, mean over seeds")
        a.legend(fontsize=6)
        a.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", nargs="+")
    ap.add_argument("--out-dir", default=None, help="write convergence_n.csv and convergence_n.png here")
    ap.add_argument("--json", default=None, help="write the fits as JSON")
    ap.add_argument("--no-plot", action="store_true")
    args = ap.parse_args()
    header, raw, rows = read(args.csv)
    for need in ("n", "ratio", "ksr", "kn", "E_avg", "nu_avg"):
        if need not in header:
            sys.exit(f"extrapolate_n: column '{need}' missing")
    result = analyse(rows)
    print_report(result)
    if args.out_dir:
        os.makedirs(args.out_dir, exist_ok=True)
        with open(os.path.join(args.out_dir, "convergence_n.csv"), "w", newline="") as f:
            wr = csv.writer(f, lineterminator="\n")
            wr.writerow(header)
            wr.writerows(raw)
        if not args.no_plot:
            plot(result, os.path.join(args.out_dir, "convergence_n.png"))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
