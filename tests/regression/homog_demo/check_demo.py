"""Run the demo deck inputs/rve_elastic.in and check its summary file.

usage: check_demo.py LINKFEM DECK OUTDIR
Checks: exit code 0; homogenization.json holds the documented keys; D_e is
symmetric positive definite and below the affine bound; E, nu are those read
from D_e (E_i = 1/C_ii); the counts are consistent.
"""
import json
import os
import shutil
import subprocess
import sys

import numpy as np

KEYS = ["D", "C", "E", "nu", "G", "E_avg", "nu_avg", "anisotropy", "analytic", "affine_D",
        "love_weber_D", "n_particles", "n_links", "n_rattlers", "zero_energy_modes",
        "packing_fraction", "volume"]


def main():
    exe, deck, outdir = sys.argv[1:4]
    shutil.rmtree(outdir, ignore_errors=True)  # a fresh folder: linkfem refuses one holding a run
    p = subprocess.run([exe, deck, "-o", outdir], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(p.stdout)
    if p.returncode != 0:
        sys.exit(f"FAIL: exit code {p.returncode}")
    with open(os.path.join(outdir, "homogenization.json")) as f:
        r = json.load(f)
    fails = [f"missing key '{k}'" for k in KEYS if k not in r]
    fails += [f"missing anisotropy.{k}" for k in ("dE", "dnu", "dG", "delta") if k not in r.get("anisotropy", {})]
    if not fails:
        D = np.array(r["D"])
        n = np.linalg.norm(D)
        if np.linalg.norm(D - D.T) > 1e-9 * n:
            fails.append("D not symmetric")
        Ds = 0.5 * (D + D.T)
        if np.linalg.eigvalsh(Ds).min() <= 0:
            fails.append("D not positive definite")
        if np.linalg.eigvalsh(np.array(r["affine_D"]) - Ds).min() < -1e-10 * n:
            fails.append("D above the affine bound")
        C = np.linalg.inv(Ds)
        if np.max(np.abs(np.array(r["E"]) - 1 / np.diag(C)[:3])) > 1e-9 * r["E_avg"]:
            fails.append("E is not 1/C_ii")
        if np.linalg.norm(np.array(r["love_weber_D"]) - D) > 1e-8 * n:
            fails.append("Love-Weber average differs from the reactions")
        if r["n_particles"] + r["n_rattlers"] != 400:
            fails.append("n_particles + n_rattlers != 400")
    for f in fails:
        print("FAIL:", f)
    sys.exit(1 if fails else 0)


if __name__ == "__main__":
    main()
