#!/usr/bin/python3
"""Figures of the micro-macro study (docs/model.md section 4) from `linkfem sweep` CSVs.

  scripts/plot_micro_macro.py --vs-n vsN.csv --vs-ksr ksr.csv [more.csv ...] --out docs/figures

--vs-n: rows over N, seeds, I_R, k_S/k_N  -> fig04 (phi vs N), fig08-fig12 (vs N, mean +- std over seeds)
--vs-ksr: rows over k_S/k_N at fixed N     -> fig13-fig16 (one I_R each), fig17 (nu, all I_R)
Points are means over the packings (seeds) with error bars of one standard deviation;
lines in fig13-17 are (26)-(27) with the mean sum A L / V of the rows.
Also writes the per-point means as CSV next to the PNGs (fig*.csv)."""
import argparse
import csv
import math
import os
from collections import defaultdict

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(paths):
    rows = []
    for p in paths:
        with open(p) as f:
            rows += list(csv.DictReader(f))
    for r in rows:
        for k, v in list(r.items()):
            try:
                r[k] = float(v)
            except (TypeError, ValueError):
                pass
    return rows


def group(rows, keys, value):
    g = defaultdict(list)
    for r in rows:
        g[tuple(r[k] for k in keys)].append(value(r))
    return {k: (np.mean(v), np.std(v, ddof=1) if len(v) > 1 else 0.0, len(v)) for k, v in sorted(g.items())}


def save_table(path, header, lines):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for l in lines:
            f.write(",".join(f"{x:.8g}" if isinstance(x, float) else str(x) for x in l) + "\n")


QUANT = {
    "E": ("E_avg / k_N", lambda r: r["E_avg"] / r["kn"]),
    "nu": ("nu_avg", lambda r: r["nu_avg"]),
    "dE": ("dE / E (29)", lambda r: r["dE"]),
    "dnu": ("dnu / nu (30)", lambda r: r["dnu"]),
    "dG": ("dG / G (31)", lambda r: r["dG"]),
    "delta": ("Delta / E (32)", lambda r: r["delta"]),
}


def vs_n(rows, out):
    # Fig. 4: packing fraction, one value per packing (n, seed).
    seen = {}
    for r in rows:
        seen[(r["n"], r["seed"])] = r["packing_fraction"]
    phi = defaultdict(list)
    for (n, _), v in seen.items():
        phi[n].append(v)
    ns = sorted(phi)
    m = [np.mean(phi[n]) for n in ns]
    s = [np.std(phi[n], ddof=1) if len(phi[n]) > 1 else 0 for n in ns]
    plt.figure(figsize=(5, 3.6))
    plt.errorbar(ns, m, yerr=s, fmt="o-", capsize=3, label="generated packings (mean +- std)")
    plt.axhline(0.64, ls="--", c="gray", label="random close packing 0.64")
    plt.axhline(0.625, ls=":", c="k", label="study, large N: 0.625")
    plt.xscale("log")
    plt.xlabel("N")
    plt.ylabel("packing fraction phi")
    plt.legend(fontsize=7)
    plt.tight_layout()
    plt.savefig(os.path.join(out, "fig04_phi_vs_N.png"), dpi=130)
    plt.close()
    save_table(os.path.join(out, "fig04_phi_vs_N.csv"), ["n", "phi_mean", "phi_std", "packings"],
               [(n, float(a), float(b), len(phi[n])) for n, a, b in zip(ns, m, s)])

    figs = [("fig08_E_nu_vs_N", ["E", "nu"]), ("fig09_dE_vs_N", ["dE"]), ("fig10_dnu_vs_N", ["dnu"]),
            ("fig11_dG_vs_N", ["dG"]), ("fig12_delta_vs_N", ["delta"])]
    combos = sorted({(r["ratio"], r["ksr"]) for r in rows})
    cmap = plt.get_cmap("tab10")
    for name, quants in figs:
        fig, axes = plt.subplots(1, len(quants), figsize=(5.2 * len(quants), 3.8), squeeze=False)
        table = []
        for ax, q in zip(axes[0], quants):
            label, fn = QUANT[q]
            g = group(rows, ["ratio", "ksr", "n"], fn)
            for c, (ratio, ksr) in enumerate(combos):
                pts = [(k[2], v) for k, v in g.items() if k[0] == ratio and k[1] == ksr]
                x = np.array([p[0] for p in pts])
                y = np.array([p[1][0] for p in pts])
                e = np.array([p[1][1] for p in pts])
                ls = ["-", "--", ":", "-."][sorted({cc[0] for cc in combos}).index(ratio) % 4]
                col = cmap(sorted({cc[1] for cc in combos}).index(ksr) % 10)
                ax.plot(x, y, ls, marker="o", ms=3, color=col, label=f"I_R={ratio:g}, kS/kN={ksr:g}")
                ax.fill_between(x, y - e, y + e, color=col, alpha=0.15)
                table += [(q, ratio, ksr, int(p[0]), float(p[1][0]), float(p[1][1]), p[1][2]) for p in pts]
            ax.set_xscale("log")
            if q in ("dE", "dnu", "dG", "delta"):
                ax.set_yscale("log")
            ax.set_xlabel("N")
            ax.set_ylabel(label)
        axes[0][-1].legend(fontsize=6, ncol=2)
        fig.suptitle("mean over seeds, band = +- 1 std", fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, name + ".png"), dpi=130)
        plt.close(fig)
        save_table(os.path.join(out, name + ".csv"), ["quantity", "ratio", "ksr", "n", "mean", "std", "seeds"],
                   table)


def extrapolate(rows, out, n_min=200):
    """E/k_N and nu at N -> infinity: weighted least squares y = y_inf + a N^-p over the
    means at N >= n_min (weights 1/sem^2), for p = 1 and p = 1/2; the error estimate is
    the fit's standard error combined with the spread between the two forms."""
    combos = sorted({(r["ratio"], r["ksr"]) for r in rows})
    table = []
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for c, (ratio, ksr) in enumerate(combos):
        rr = [r for r in rows if r["ratio"] == ratio and r["ksr"] == ksr]
        line = [ratio, ksr]
        for ax, q in zip(axes, ["E", "nu"]):
            g = group(rr, ["n"], QUANT[q][1])
            ns = np.array([k[0] for k in g if k[0] >= n_min])
            ys = np.array([g[(n,)][0] for n in ns])
            sem = np.array([max(g[(n,)][1], 1e-12) / math.sqrt(g[(n,)][2]) for n in ns])
            fits = []
            for p in (1.0, 0.5):
                A = np.vstack([np.ones_like(ns), ns ** -p]).T / sem[:, None]
                coef, *_ = np.linalg.lstsq(A, ys / sem, rcond=None)
                cov = np.linalg.inv(A.T @ A)
                fits.append((coef[0], math.sqrt(cov[0, 0]), coef[1]))
            y_inf = fits[0][0]
            err = math.hypot(fits[0][1], abs(fits[0][0] - fits[1][0]))
            line += [y_inf, err, fits[1][0]]
            x_all = np.array([k[0] for k in g])
            col = plt.get_cmap("tab10")(c % 10)
            ax.errorbar(1 / x_all, [g[(n,)][0] for n in x_all], yerr=[g[(n,)][1] for n in x_all], fmt="o",
                        color=col, ms=3, capsize=2, label=f"I_R={ratio:g}, kS/kN={ksr:g}")
            xx = np.linspace(0, 1 / n_min, 20)
            ax.plot(xx, fits[0][0] + fits[0][2] * xx, "-", color=col, lw=0.8)
            ax.errorbar([0], [y_inf], yerr=[err], fmt="s", color=col, ms=4)
            ax.set_xlabel("1 / N")
            ax.set_ylabel(QUANT[q][0])
        table.append(line)
    axes[1].legend(fontsize=6, ncol=2)
    fig.suptitle(f"extrapolation to N -> infinity (fit y_inf + a/N over N >= {n_min}; squares at 1/N = 0)",
                 fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig18_extrapolation.png"), dpi=130)
    plt.close(fig)
    save_table(os.path.join(out, "fig18_extrapolation.csv"),
               ["ratio", "ksr", "E_inf", "E_inf_err", "E_inf_sqrt_fit", "nu_inf", "nu_inf_err", "nu_inf_sqrt_fit"],
               table)


def analytic(ksr, sal):
    nu = (1 - ksr) / (4 + ksr)  # (26)
    e = sal / 3 * (2 + 3 * ksr) / (4 + ksr)  # (27), E / k_N
    return e, nu


def vs_ksr(rows, out):
    ratios = sorted({r["ratio"] for r in rows})
    table = []
    fig17, ax17 = plt.subplots(figsize=(5.5, 4))
    xs = np.logspace(-3.5, 3.5, 200)
    for k, ratio in enumerate(ratios):
        rr = [r for r in rows if r["ratio"] == ratio]
        gE = group(rr, ["ksr"], QUANT["E"][1])
        gn = group(rr, ["ksr"], QUANT["nu"][1])
        sal = np.mean([r["sum_area_length_over_volume"] for r in rr])
        ns = sorted({int(r["n"]) for r in rr})
        x = np.array([key[0] for key in gE])
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.8))
        a1.errorbar(x, [v[0] for v in gE.values()], yerr=[v[1] for v in gE.values()], fmt="o", capsize=3,
                    label=f"numerical, N = {ns}")
        a1.plot(xs, [analytic(a, sal)[0] for a in xs], "-", label="(27)")
        a1.set_xscale("log")
        a1.set_yscale("log")
        a1.set_xlabel("k_S / k_N")
        a1.set_ylabel("E / k_N")
        a1.legend(fontsize=7)
        a2.errorbar(x, [v[0] for v in gn.values()], yerr=[v[1] for v in gn.values()], fmt="o", capsize=3,
                    label="numerical")
        a2.plot(xs, [analytic(a, sal)[1] for a in xs], "-", label="(26)")
        a2.set_xscale("log")
        a2.set_xlabel("k_S / k_N")
        a2.set_ylabel("nu")
        a2.legend(fontsize=7)
        fig.suptitle(f"I_R = {ratio:g}: points mean +- std over packings", fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"fig{13 + k}_E_nu_vs_ksr_IR{ratio:g}.png"), dpi=130)
        plt.close(fig)
        ax17.errorbar(x, [v[0] for v in gn.values()], yerr=[v[1] for v in gn.values()], fmt="o", ms=4, capsize=2,
                      label=f"I_R = {ratio:g}")
        for key in gE:
            e_an, nu_an = analytic(key[0], sal)
            table.append((ratio, key[0], float(gE[key][0]), float(gE[key][1]), e_an, float(gn[key][0]),
                          float(gn[key][1]), nu_an, gE[key][2]))
    ax17.plot(xs, [analytic(a, 1)[1] for a in xs], "k-", label="(26)")
    ax17.set_xscale("log")
    ax17.set_xlabel("k_S / k_N")
    ax17.set_ylabel("nu")
    ax17.legend(fontsize=7)
    fig17.tight_layout()
    fig17.savefig(os.path.join(out, "fig17_nu_vs_ksr_all.png"), dpi=130)
    plt.close(fig17)
    save_table(os.path.join(out, "fig13_17_vs_ksr.csv"),
               ["ratio", "ksr", "E_over_kn", "E_std", "E_eq27", "nu", "nu_std", "nu_eq26", "packings"], table)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vs-n", nargs="*", default=[])
    ap.add_argument("--vs-ksr", nargs="*", default=[])
    ap.add_argument("--ksr-n", default="",
                    help="I_R:N pairs, e.g. 1.3:800,5:400: keep only rows of that N for that I_R in --vs-ksr")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    if a.vs_n:
        rows = read(a.vs_n)
        vs_n(rows, a.out)
        extrapolate(rows, a.out)
    if a.vs_ksr:
        rows = read(a.vs_ksr)
        if a.ksr_n:
            keep = {float(p.split(":")[0]): float(p.split(":")[1]) for p in a.ksr_n.split(",")}
            rows = [r for r in rows if keep.get(r["ratio"], r["n"]) == r["n"]]
        vs_ksr(rows, a.out)


if __name__ == "__main__":
    main()
