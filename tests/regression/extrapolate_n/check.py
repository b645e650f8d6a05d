#!/usr/bin/python3
"""scripts/extrapolate_n.py on synthetic sweep rows whose N -> infinity limits are known.

  check.py SCRIPT WORKDIR

E_avg/k_N = 0.7 + 0.3/N (alpha = 1) and nu_avg = 0.2 + 0.05/sqrt(N) (alpha = 1/2), each plus
seeded Gaussian noise of standard deviation 0.005/sqrt(N) (seed scatter of a random packing),
5 "seeds" at each N; dE = 0.1/sqrt(N) times a 2 % noise. The script must recover
  - 0.7 within its reported error (and the error must be small: < 1e-3, else any answer passes),
  - the free exponent of E near 1 and of nu near 1/2 (so it does not just return the fixed model),
  - a bad chi^2 for nu with alpha = 1 fixed (the comparison of residuals can tell the models apart),
  - 0.2 for nu with alpha = 1/2 fixed, within its error,
  - the slope -1/2 of dE on log-log."""
import csv
import json
import math
import os
import subprocess
import sys

import numpy as np

script, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
rng = np.random.default_rng(2024)
path = os.path.join(work, "synthetic.csv")
with open(path, "w", newline="") as f:
    w = csv.writer(f, lineterminator="\n")
    w.writerow(["n", "seed", "ratio", "ksr", "kn", "E_avg", "nu_avg", "dE"])
    for n in (30, 100, 300, 1000, 3000, 10000):
        for s in range(1, 6):
            sd = 0.005 / math.sqrt(n)
            kn = 2.0  # E_avg is in units of k_N: the script must divide
            e = kn * (0.7 + 0.3 / n + rng.normal(0, sd))
            nu = 0.2 + 0.05 / math.sqrt(n) + rng.normal(0, sd)
            de = 0.1 / math.sqrt(n) * (1 + rng.normal(0, 0.02))
            w.writerow([n, s, 1.3, 0.25, kn, repr(e), repr(nu), repr(de)])

out = os.path.join(work, "fit.json")
r = subprocess.run([sys.executable, script, path, "--no-plot", "--json", out], capture_output=True, text=True)
print(r.stdout)
if r.returncode != 0:
    print(r.stderr)
    sys.exit("extrapolate_n.py failed")
g = json.load(open(out))
assert len(g) == 1, g
g = g[0]
fails = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        fails.append(what)


E, nu = g["fits"]["E"], g["fits"]["nu"]
check(abs(E["X_inf"] - 0.7) <= 2 * E["X_inf_err"], f"E_inf = {E['X_inf']:.6f} +- {E['X_inf_err']:.2g} contains 0.7")
check(0 < E["X_inf_err"] < 1e-3, f"error of E_inf {E['X_inf_err']:.2g} in (0, 1e-3)")
check(abs(E["fixed"]["1.0"]["a"] - 0.3) < 0.1, f"E: a = {E['fixed']['1.0']['a']:.3f} near 0.3")
check(0.7 <= E["free"]["alpha"] <= 1.3, f"E: free alpha = {E['free']['alpha']:.2f} near 1")
check(E["free"]["alpha_lo"] <= 1.0 <= E["free"]["alpha_hi"], "E: alpha = 1 inside the alpha interval")
check(E["bias_resolved"], "E: the 1/N bias is resolved")
check(0.3 <= nu["free"]["alpha"] <= 0.7, f"nu: free alpha = {nu['free']['alpha']:.2f} near 1/2")
f1 = nu["fixed"]["1.0"]
check(f1["chi2"] / f1["dof"] > 3, f"nu: alpha = 1 fixed rejected by its residuals (chi2/dof = {f1['chi2'] / f1['dof']:.1f})")
fh = nu["fixed"]["0.5"]
check(abs(fh["X_inf"] - 0.2) <= 2 * fh["X_inf_se"], f"nu: alpha = 1/2 gives {fh['X_inf']:.6f} +- {fh['X_inf_se']:.2g}")
sl = g["aniso"]["dE"]
check(abs(sl["slope"] + 0.5) < 0.05, f"dE slope {sl['slope']:.3f} near -1/2")
sys.exit(1 if fails else 0)
