#!/usr/bin/env python3
"""Performance regression check that counts work, not seconds (issue 9).

Runs the homogenization of a 400-particle packing with the default (direct) and
the AMG solver and checks
  - the Krylov iterations per load case against a recorded baseline (+20 %),
  - that assembly needed no malloc (exact preallocation),
  - that the number of stored matrix entries equals 36 x the number of node
    pairs that share a link, counted here independently from the packing by a
    brute-force periodic pair search (plus diagonal and macro-strain blocks),
  - that the quasi-static tension of the same cell takes one Newton iteration per
    step while every link is elastic (the problem is linear there, so an exact
    Newton step solves it: more means a predictor or Jacobian fault), with the
    GMRES iterations per step against a recorded baseline (+20 %),
  - that IMPL-EX (integration implex) takes the same cell through the peak and
    the stress drop in 40 steps with Newton and CG iterations and
    preconditioner set-ups in all against a recorded baseline (+20 %).
usage: check_counts.py LINKFEM PACKING OUTDIR
"""
import csv
import itertools
import json
import re
import os
import shutil
import subprocess
import sys

import numpy as np

exe, packing, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)  # a fresh folder: linkfem refuses one holding a run
packing = os.path.abspath(packing)
RATIO = 1.05
# Iterations per load case, measured: GAMG took 25 with PETSc's default graph
# threshold and 17 with LinkFEM's default 0.01 (src/fem/linear_solver.cpp) at a
# relative residual of 1e-12; 13 at the homogenization's 1e-10 (energy form of
# D_e, src/fem/linear_solver.hpp kHomogenizationRtol).
BASELINE = {"direct": 2, "gamg": 13}
# GMRES iterations per elastic quasi-static step with the default solver (GAMG
# on the particles, the frame strains through their Schur complement), measured: 22.
QS_BASELINE = 22
QS_ELASTIC_STEPS = 4  # the first link reaches eps0 = 1e-4 after step 5 at 2e-5 per step
# IMPL-EX, the first 40 steps (through the peak, cut there, to 0.92 of it),
# measured: 126 Newton iterations (with the corrections at the steps' loads
# that implex_tolerance 1e-3 asks for), 3 021 CG iterations and the
# preconditioner set-ups printed in the summary (kept across steps).
IMPLEX_STEPS, IMPLEX_BASELINE = 40, {"snes_its": 126, "ksp_its": 3021, "pc_setups": 1}



def limit(baseline):
    """The most a count may reach: its baseline + 20 %, rounded up."""
    return int(baseline * 1.2 + 0.999)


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
    print(f"{name}: iterations {j['iterations']} (limit {limit(BASELINE[name])}), nonzeros {j['matrix_nonzeros']:.0f} "
          f"(expected {expected_nnz}), mallocs {j['matrix_mallocs']:.0f}")
    if its > limit(BASELINE[name]):
        failures.append(f"{name}: {its} iterations per load case, baseline {BASELINE[name]} (+20 %)")
    if j["matrix_mallocs"] != 0:
        failures.append(f"{name}: {j['matrix_mallocs']} mallocs during assembly (preallocation not exact)")
    if j["matrix_nonzeros"] != expected_nnz:
        failures.append(f"{name}: {j['matrix_nonzeros']} stored entries, the link pattern needs {expected_nnz}")

# Quasi-static: the first steps are elastic (no link damaged, checked below).
qdeck = os.path.join(out, "qs.in")


def tension_deck(path, name, integration):
    with open(path, "w") as f:
        f.write(f'Analysis quasistatic vtk_every 0 checkpoint_every 0 integration {integration}\n'
                f'Packing file "{packing}"\nLinks ratio {RATIO} material 1\n'
                'Material 1 LinkDamagePlastic kn 1.0 ks 0.25 eps0 1e-4 epsf 5e-4 c0 2e-4\n'
                'Load uniaxial angles 0 0 strain 3e-3 steps 150\n'
                f'Output dir "{os.path.join(out, name)}"\n')


tension_deck(qdeck, "qs", "implicit")
subprocess.run([exe, qdeck, "-linkfem_stop_after_step", str(QS_ELASTIC_STEPS)], check=True,
               stdout=subprocess.DEVNULL)
with open(os.path.join(out, "qs", "steps.csv")) as f:
    steps = list(csv.DictReader(f))
print("quasistatic: Newton its " + str([int(r["snes_its"]) for r in steps]) +
      ", GMRES its " + str([int(r["ksp_its"]) for r in steps]) + f" (limit {limit(QS_BASELINE)})")
if len(steps) != QS_ELASTIC_STEPS:
    failures.append(f"quasistatic: {len(steps)} steps, asked for {QS_ELASTIC_STEPS}")
for r in steps:
    if int(r["n_damaged"]) != 0:
        failures.append(f"quasistatic: step {r['step']} damaged links; the check needs elastic steps")
    if int(r["snes_its"]) != 1:
        failures.append(f"quasistatic: step {r['step']} took {r['snes_its']} Newton iterations, an elastic step needs 1")
    if int(r["ksp_its"]) > limit(QS_BASELINE):
        failures.append(f"quasistatic: step {r['step']} took {r['ksp_its']} GMRES iterations, baseline {QS_BASELINE}")

# IMPL-EX through the peak: the work in all, and that the peak was passed.
ideck = os.path.join(out, "implex.in")
tension_deck(ideck, "implex", "implex")
text = subprocess.run([exe, ideck, "-linkfem_stop_after_step", str(IMPLEX_STEPS)], check=True,
                      stdout=subprocess.PIPE, text=True).stdout
with open(os.path.join(out, "implex", "steps.csv")) as f:
    steps = list(csv.DictReader(f))
s_load = [float(r["S_load"]) for r in steps]
work = {k: sum(int(r[k]) for r in steps) for k in IMPLEX_BASELINE if k != "pc_setups"}
setups = re.search(r"(\d+) preconditioner set-ups", text)
work["pc_setups"] = int(setups.group(1)) if setups else 10**9
print(f"implex: {len(steps)} steps, end {s_load[-1] / max(s_load):.3f} of the peak, " +
      ", ".join(f"{k} {work[k]} (limit {limit(b)})" for k, b in IMPLEX_BASELINE.items()))
if len(steps) != IMPLEX_STEPS or s_load[-1] > 0.95 * max(s_load):
    failures.append(f"implex: {len(steps)} steps ending at {s_load[-1] / max(s_load):.3f} of the peak; "
                    f"expected {IMPLEX_STEPS} steps past the peak")
for k, b in IMPLEX_BASELINE.items():
    if work[k] > limit(b):
        failures.append(f"implex: {work[k]} {k} in {IMPLEX_STEPS} steps, baseline {b} (+20 %)")
if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print("work counts OK")
