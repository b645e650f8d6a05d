"""`linkfem sweep` serially and under mpirun: the same rows.

usage: check_sweep_mpi.py LINKFEM DATA OUTDIR MPIEXEC [MPIEXEC ARGS...]

Generated packings (N = 300, seeds 1 and 2, each run with its own cache, so
that rank 0 generates them afresh) on 1, 2 and 3 ranks, and a packing file with
a missing one beside it. Each parallel row must match the serial row of the
same (N, seed, I_R, k_S/k_N): counts exactly, D_e to a relative 1e-10 (the
same systems, distributed: only rounding may differ). The missing file is
skipped with the same message on every rank count, and the sweep goes on.
"""
import csv
import os
import shutil
import subprocess
import sys

import numpy as np

TOL = 1e-10
exe, data, out = sys.argv[1:4]
mpiexec = sys.argv[4:]
ok = True


def check(name, cond, detail):
    global ok
    print(("ok   " if cond else "FAIL ") + name + ": " + detail, flush=True)
    ok &= bool(cond)


def run(cmd):
    print("+", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(p.stdout[-3000:])
    if p.returncode != 0:
        sys.exit(f"FAIL: exit code {p.returncode}")
    return p.stdout


def rows(path):
    with open(path) as f:
        return {(r["n"], r["seed"], r["ratio"], r["ksr"]): r for r in csv.DictReader(f)}


def D(r):
    return np.array([[float(r[f"D{i}{j}"]) for j in range(1, 7)] for i in range(1, 7)])


COUNTS = ("n_particles", "n_links", "n_periodic_links", "n_rattlers", "n_links_removed", "n_two_link_particles")
shutil.rmtree(out, ignore_errors=True)
generated = ["sweep", "--n", "300", "--seeds", "1,2", "--ratio", "1.05,1.3", "--ksr", "0.25,1", "--quiet"]
files = ["sweep", "--packings", os.path.join(data, "yade_N100_s1.txt") + "," + os.path.join(out, "missing.txt"),
         "--ratio", "1.05", "--ksr", "0.25,2"]
ref, ref_log = None, None
for np_ in (1, 2, 3):
    launch = [exe] if np_ == 1 else mpiexec + ["-n", str(np_), exe]
    d = os.path.join(out, f"np{np_}")
    run(launch + generated + ["--out", os.path.join(d, "generated.csv")])
    log = run(launch + files + ["--out", os.path.join(d, "files.csv")])
    got = {**rows(os.path.join(d, "generated.csv")), **rows(os.path.join(d, "files.csv"))}
    skipped = [line for line in log.splitlines() if line.startswith("sweep: skipped")]
    check(f"{np_} rank(s): the missing file skipped once", len(skipped) == 1 and "missing.txt" in skipped[0],
          " | ".join(skipped))
    check(f"{np_} rank(s): rows", len(got) == 10, f"{len(got)} (8 generated + 2 from the file)")
    if ref is None:
        ref, ref_log = got, skipped
        continue
    check(f"{np_} rank(s): skip message = serial", skipped == ref_log, "")
    worst, where = 0.0, ""
    for key, r in ref.items():
        if key not in got:
            check(f"{np_} rank(s): row {key}", False, "missing")
            continue
        for c in COUNTS:
            if r[c] != got[key][c]:
                check(f"{np_} rank(s): {c} of {key}", False, f"{got[key][c]} vs serial {r[c]}")
        e = np.linalg.norm(D(got[key]) - D(r)) / np.linalg.norm(D(r))
        if e > worst:
            worst, where = e, str(key)
    check(f"{np_} rank(s): D_e = serial", worst < TOL, f"max relative difference {worst:.1e} {where}")

if not ok:
    sys.exit("FAIL")
print("all checks passed")
