#!/usr/bin/env python3
"""Performance regression check that counts work, not seconds (issue 9).

Runs the homogenization of a 400-particle packing with the default (direct) and
the AMG solver and checks
  - the Krylov iterations per load case against a recorded baseline (+20 %),
  - that assembly needed no malloc (exact preallocation),
  - that the number of stored matrix entries equals 36 x the number of node
    pairs that share a link, counted here independently from the packing by a
    brute-force periodic pair search (plus diagonal and macro-strain blocks).
usage: check_counts.py LINKFEM PACKING OUTDIR
"""
import itertools
import json
import os
import subprocess
import sys

import numpy as np

exe, packing, out = sys.argv[1:4]
packing = os.path.abspath(packing)
RATIO = 1.05
# Iterations per load case, measured: GAMG took 25 with PETSc's default graph
# threshold and 17 with LinkFEM's default 0.01 (src/fem/linear_solver.cpp).
BASELINE = {"direct": 2, "gamg": 17}

os.makedirs(out, exist_ok=True)
deck = os.path.join(out, "counts.in")
with open(deck, "w") as f:
    f.write(f'Analysis homogenization\nPacking file "{packing}"\nLinks ratio {RATIO} material 1\n'
            'Material 1 LinkElastic kn 1 ks 0.25\n')


def run(name, *opts):
    d = os.path.join(out, name)
    subprocess.run([exe, deck, "-o", d, "-linkfem_count_modes", "0", *opts], check=True, stdout=subprocess.DEVNULL)
    return json.load(open(os.path.join(d, "homogenization.json")))


# Independent count of the sparsity pattern.
lines = open(packing).read().splitlines()
cell = np.array([float(v) for v in lines[0].split()[2:5]])
xr = np.array([[float(v) for v in l.split()] for l in lines[1:] if l.strip() and not l.startswith("#")])
x, r = xr[:, :3], xr[:, 3]
n = len(x)
pairs, periodic = set(), set()
for k in itertools.product((-1, 0, 1), repeat=3):
    shift = np.array(k) * cell
    d = np.linalg.norm(x[None, :, :] + shift - x[:, None, :], axis=2)
    close = d <= RATIO * (r[:, None] + r[None, :])
    for i, j in zip(*np.nonzero(close)):
        if i == j and k == (0, 0, 0):
            continue
        if i != j:
            pairs.add((min(i, j), max(i, j)))
        if k != (0, 0, 0):
            periodic.update((i, j))
blocks = (n + 1) + 2 * len(pairs) + 2 * len(periodic)
expected_nnz = 36 * blocks

failures = []
for name, opts in (("direct", ()), ("gamg", ("-pc_type", "gamg"))):
    j = run(name, *opts)
    if j["n_rattlers"] != 0:
        failures.append(f"{name}: the pattern count assumes no rattlers, got {j['n_rattlers']}")
    its = max(j["iterations"])
    limit = int(BASELINE[name] * 1.2 + 0.999)
    print(f"{name}: iterations {j['iterations']} (limit {limit}), nonzeros {j['matrix_nonzeros']:.0f} "
          f"(expected {expected_nnz}), mallocs {j['matrix_mallocs']:.0f}")
    if its > limit:
        failures.append(f"{name}: {its} iterations per load case, baseline {BASELINE[name]} (+20 %)")
    if j["matrix_mallocs"] != 0:
        failures.append(f"{name}: {j['matrix_mallocs']} mallocs during assembly (preallocation not exact)")
    if j["matrix_nonzeros"] != expected_nnz:
        failures.append(f"{name}: {j['matrix_nonzeros']} stored entries, the link pattern needs {expected_nnz}")
if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print("work counts OK")
