#!/usr/bin/python3
"""Packing fraction vs N of the jamming generator (the study's fig. 4).

Runs `linkfem pack` for N = 50 ... 1e5 and several seeds, writes
docs/figures/packing_fraction.csv (one row per run) and
docs/figures/packing_fraction.png (mean and spread per N, with the study's
phi = 0.625 and random close packing 0.64 for reference).

    python3 scripts/packing_fraction_study.py [--exe build/linkfem]
        [--ns 50,100,...] [--seeds 1,2,3] [--big-seeds 1] [--threads 2]

--big-seeds applies to N >= 10000 (fewer runs where one run costs minutes).
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIELDS = ["n", "seed", "phi", "phi_jammed", "z_nonrattler", "rattler_fraction", "max_overlap_R",
          "mean_overlap_R", "force_residual", "iterations", "wall_s", "cpu_s", "threads"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "linkfem"))
    ap.add_argument("--ns", default="50,100,200,400,800,1600,3200,10000,100000")
    ap.add_argument("--seeds", default="1,2,3,4,5")
    ap.add_argument("--big-seeds", default="1,2")
    ap.add_argument("--threads", default="2")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "figures", "packing_fraction"))
    a = ap.parse_args()
    ns = [int(float(v)) for v in a.ns.split(",")]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in ns:
            seeds = a.big_seeds if n >= 10000 else a.seeds
            for seed in [int(s) for s in seeds.split(",")]:
                out = os.path.join(tmp, "p.txt")
                cmd = [a.exe, "pack", "--n", str(n), "--seed", str(seed), "--out", out, "--json",
                       "--quiet", "--threads", a.threads]
                run = subprocess.run(cmd, capture_output=True, text=True)
                if run.returncode != 0:
                    sys.exit("failed: %s\n%s" % (" ".join(cmd), run.stderr))
                rep = json.loads(run.stdout)
                row = {k: rep[k] for k in FIELDS}
                rows.append(row)
                print("N %7d seed %d  phi %.4f  z %.3f  rattlers %.3f  %.1f s" %
                      (n, seed, row["phi"], row["z_nonrattler"], row["rattler_fraction"], row["wall_s"]),
                      flush=True)
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(rows)
    plot(rows, a.out + ".png")
    print("wrote %s.csv and %s.png" % (a.out, a.out))


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    ns = sorted({r["n"] for r in rows})
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for n in ns:
        phis = [r["phi"] for r in rows if r["n"] == n]
        ax.plot([n] * len(phis), phis, ".", color="0.6")
    mean = [np.mean([r["phi"] for r in rows if r["n"] == n]) for n in ns]
    std = [np.std([r["phi"] for r in rows if r["n"] == n]) for n in ns]
    ax.errorbar(ns, mean, yerr=std, fmt="o-", color="C0", capsize=3, label="LinkFEM jamming generator")
    ax.axhline(0.64, ls="--", color="C2", label="random close packing ≈ 0.64")
    ax.axhline(0.625, ls=":", color="C3", label="the study (YADE), large N ≈ 0.625")
    ax.set_xscale("log")
    ax.set_xlabel("number of particles N")
    ax.set_ylabel("packing fraction φ = 4πNR³/(3C³)")
    ax.set_title("Periodic jammed packings: φ vs N (mean ± std over seeds)")
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
