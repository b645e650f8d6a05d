#!/usr/bin/python3
"""The deck's sweep CSV equals the command line's for the same arguments, and the
deck resumes as the command does.

usage: check.py LINKFEM DECK DECK_OUTDIR CLI_CSV

1. DECK_OUTDIR/sweep.csv and CLI_CSV: the same header, the same rows in the same
   order, every column equal except the wall times (t_*): numbers to 1e-12 of
   their matrix' (or their own) scale: both ran the same code on the same
   packings, so they agree to the last digit.
2. Resume: the deck CSV is cut to its first 3 rows plus half a line (a run killed
   while writing), the deck is run again, and it must say it computed the 5
   missing rows and found 3, and its CSV must again equal the command line's
   (to 1e-10: one row now had a solver set-up of its own, see below).
"""
import csv
import os
import subprocess
import sys

exe, deck, outdir, cli_csv = sys.argv[1:5]
deck_csv = os.path.join(outdir, "sweep.csv")
N_ROWS = 8  # 2 packings x 2 I_R x 2 k_S/k_N


def read(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def compare(a_path, b_path, tol, skip_iterations):
    ha, ra = read(a_path)
    hb, rb = read(b_path)
    assert ha == hb, "headers differ"
    assert len(ra) == len(rb) == N_ROWS, f"expected {N_ROWS} rows each, got {len(ra)} and {len(rb)}"
    col = {h: k for k, h in enumerate(ha)}
    bad = []
    for r, (x, y) in enumerate(zip(ra, rb)):
        for k, h in enumerate(ha):
            if h.startswith("t_") or (skip_iterations and h.startswith("iterations")):
                continue
            if h in ("packing", "solver"):
                if x[k] != y[k]:
                    bad.append(f"row {r} {h}: {x[k]!r} vs {y[k]!r}")
                continue
            a, b = float(x[k]), float(y[k])
            scale = abs(a)
            for m in ("D", "C", "affine_D", "love_weber_D"):
                if len(h) == len(m) + 2 and h.startswith(m) and h[len(m):].isdigit():
                    scale = max(abs(float(x[col[f"{m}{i}{j}"]])) for i in range(1, 7) for j in range(1, 7))
            if abs(a - b) > tol * scale:
                bad.append(f"row {r} {h}: {a!r} vs {b!r}")
    assert not bad, "deck and command line differ:\n  " + "\n  ".join(bad[:20])
    return ra


rows = compare(deck_csv, cli_csv, 1e-12, False)
# The key columns: one row per combination, in the command line's order.
keys = [(r[0], r[1], float(r[2]), float(r[3])) for r in rows]
assert keys == [(n, s, ir, a) for n in ["120"] for s in ["1", "2"] for ir in [1.05, 1.3] for a in [0.25, 4.0]], keys
print(f"deck and command line: {len(rows)} equal rows")

with open(deck_csv) as f:
    lines = f.readlines()
with open(deck_csv, "w") as f:
    f.writelines(lines[:4])
    f.write(lines[4][: len(lines[4]) // 2])
env = dict(os.environ)
env.setdefault("OMPI_MCA_ess_singleton_isolated", "1")
p = subprocess.run([exe, deck, "-o", outdir, "-linkfem_count_modes", "false"], capture_output=True, text=True,
                   env=env, timeout=240)
print(p.stdout + p.stderr)
assert p.returncode == 0, f"the resumed deck run failed with status {p.returncode}"
want = f"sweep: {N_ROWS} runs: 5 computed, 3 already in"
assert want in p.stdout, "the resumed run did not say: " + want
# The row computed again for (seed 1, I_R 1.3, k_S/k_N 4) had its own solver
# set-up this time instead of the one reused from k_S/k_N 0.25: equal to the
# sweep's exactness bound, iteration counts aside.
compare(deck_csv, cli_csv, 1e-10, True)
print("resumed deck run: 5 rows computed, 3 kept, CSV equal to the command line's again")
