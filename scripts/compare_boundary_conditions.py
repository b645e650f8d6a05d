#!/usr/bin/python3
"""Periodic vs kinematic boundary conditions (the study's section 3): E_avg and
nu_avg of the cell vs N under periodic conditions, under kinematic ones (the
particles within a layer of the faces move affinely, the interior is solved;
links through the faces kept), for the same cut out as a specimen (links
through the faces dropped), and the affine bound (21).

For each N and seed: `linkfem pack` makes the packing, a deck with
`Analysis homogenization_kinematic` computes all of them on the same particles.
Writes OUT.csv (one row per run) and OUT.png.

Sample run:
  /usr/bin/python3 scripts/compare_boundary_conditions.py --linkfem build/linkfem \
      --ns 100,200,400,800,1400,2000 --seeds 1,2,3 --out docs/figures/boundary_conditions
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

KINDS = ["periodic", "kinematic", "kinematic_open", "affine"]
LABELS = {"periodic": "periodic", "kinematic": "kinematic (links through faces kept)",
          "kinematic_open": "kinematic, cut specimen", "affine": "affine bound (21)"}


def run_case(exe, n, seed, ratio, kn, ks, layer, work):
    work = os.path.abspath(work)  # the deck's paths are relative to the deck
    pack = os.path.join(work, f"pack_N{n}_s{seed}.txt")
    if not os.path.exists(pack):
        subprocess.run([exe, "pack", "--n", str(n), "--seed", str(seed), "--out", pack], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deck = os.path.join(work, f"bc_N{n}_s{seed}.in")
    out = os.path.join(work, f"out_N{n}_s{seed}")
    with open(deck, "w") as f:
        f.write(f"Analysis homogenization_kinematic layer {layer}\n"
                f"Packing file \"{pack}\"\n"
                f"Links ratio {ratio} material 1\n"
                f"Material 1 LinkElastic kn {kn} ks {ks}\n"
                f"Output dir \"{out}\"\n")
    subprocess.run([exe, deck, "--overwrite"], check=True, stdout=subprocess.DEVNULL)  # a rerun recomputes
    with open(os.path.join(out, "homogenization_kinematic.json")) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--linkfem", default="build/linkfem")
    ap.add_argument("--ns", default="100,200,400,800,1400,2000")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--ratio", type=float, default=1.05)
    ap.add_argument("--kn", type=float, default=1.0)
    ap.add_argument("--ks", type=float, default=0.25)
    ap.add_argument("--layer", type=float, default=None, help="in units of R (default 2 I_R)")
    ap.add_argument("--out", default="docs/figures/boundary_conditions")
    a = ap.parse_args()
    layer = a.layer if a.layer is not None else 2.0 * a.ratio
    ns = [int(s) for s in a.ns.split(",")]
    seeds = [int(s) for s in a.seeds.split(",")]
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for n in ns:
            for seed in seeds:
                r = run_case(a.linkfem, n, seed, a.ratio, a.kn, a.ks, layer, work)
                row = {"N": n, "seed": seed, "n_particles": r["n_particles"], "n_boundary": r["n_boundary"],
                       "layer_over_R": layer, "ratio": a.ratio, "ks_over_kn": a.ks / a.kn}
                for k in KINDS:
                    row[f"E_{k}"] = r[k]["E_avg"] / a.kn
                    row[f"nu_{k}"] = r[k]["nu_avg"]
                rows.append(row)
                print(f"N {n:5d} seed {seed}: " + "  ".join(
                    f"{k} E/kN {row['E_' + k]:.4f} nu {row['nu_' + k]:.4f}" for k in KINDS), file=sys.stderr)
    with open(a.out + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for k, style in zip(KINDS, ["o-", "s-", "^--", "k:"]):
        for q, axis in (("E", ax[0]), ("nu", ax[1])):
            mean = [np.mean([r[f"{q}_{k}"] for r in rows if r["N"] == n]) for n in ns]
            std = [np.std([r[f"{q}_{k}"] for r in rows if r["N"] == n]) for n in ns]
            axis.errorbar(ns, mean, yerr=std, fmt=style, capsize=3, label=LABELS[k])
    ax[0].set_ylabel("E_avg / k_N")
    ax[1].set_ylabel("nu_avg")
    for axis in ax:
        axis.set_xscale("log")
        axis.set_xlabel("N (particles)")
        axis.grid(True, which="both", alpha=0.3)
    ax[0].legend(fontsize=8)
    fig.suptitle(f"Periodic vs kinematic boundary conditions: I_R = {a.ratio}, k_S/k_N = {a.ks / a.kn}, "
                 f"layer {layer:g} R, mean ± std over seeds {a.seeds}", fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out + ".png", dpi=120)


if __name__ == "__main__":
    main()
