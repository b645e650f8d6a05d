#!/usr/bin/python3
"""Check `linkfem pack --n 200 --seed 1` from the outside.

Usage: check_pack.py LINKFEM_EXE WORKDIR
Reads the packing file with numpy only (not with the project's reader), so a
shared bug in reader and writer cannot hide.
"""
import json
import os
import subprocess
import sys

import numpy as np

exe, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def pack(out, *extra):
    return subprocess.run([exe, "pack", "--n", "200", "--seed", "1", "--radius", "0.5",
                           "--out", out, "--json", "--quiet", *extra],
                          capture_output=True, text=True, timeout=100)


a = os.path.join(work, "pack_a.txt")
b = os.path.join(work, "pack_b.txt")
run = pack(a)
check(run.returncode == 0, "linkfem pack exits with 0 (stderr: %s)" % run.stderr.strip()[-300:])
rep = json.loads(run.stdout)

with open(a) as f:
    head = f.readline().split()
check(head[:2] == ["#", "cell"] and len(head) == 5, "first line is '# cell Cx Cy Cz'")
cell = np.array([float(v) for v in head[2:]])
data = np.loadtxt(a, comments="#")
check(data.shape == (200, 4), "200 lines 'x y z r'")
x, r = data[:, :3], data[:, 3]
check(np.all(r == 0.5), "every radius is 0.5")
check(np.all((x >= 0) & (x < cell)), "every centre in [0, C)")
phi = 4.0 / 3.0 * np.pi * np.sum(r ** 3) / np.prod(cell)
check(abs(phi - rep["phi"]) < 1e-9, "phi from the file %.10f = reported %.10f" % (phi, rep["phi"]))
check(phi > 0.60, "phi %.4f above 0.60 (random close packing of a small cell)" % phi)

# All pairs, minimum image (the cell is wider than 4 diameters).
d = x[:, None, :] - x[None, :, :]
d -= cell * np.round(d / cell)
dist = np.sqrt((d ** 2).sum(-1))
iu = np.triu_indices(200, 1)
ratio = dist[iu] / (r[:, None] + r[None, :])[iu]
check(ratio.min() >= 1 - 0.5e-3 - 1e-12,
      "no pair closer than 2R(1 - 5e-4), i.e. overlap <= 1e-3 R (min d/2R = %.8f)" % ratio.min())
touching = int(np.sum(ratio <= 1 + 1e-3))
check(touching == rep["touching_contacts"]["contacts"],
      "pairs within 2R(1 + 1e-3): %d = reported %d" % (touching, rep["touching_contacts"]["contacts"]))
z = rep["z_nonrattler"]
check(5.85 <= z <= 6.4, "coordination of the non-rattlers %.3f near isostatic 6" % z)

run_b = pack(b, "--threads", "1")
with open(a, "rb") as fa, open(b, "rb") as fb:
    check(run_b.returncode == 0 and fa.read() == fb.read(), "same seed: the same file, byte for byte")

for args, msg in ((["--n", "abc", "--seed", "1", "--out", b], "expects an integer"),
                  (["--n", "200", "--seed", "1"], "--out FILE is required"),
                  (["--n", "200", "--seed", "1", "--out", b, "--radius", "-1"], "radius must be positive"),
                  (["--n", "200", "--seed", "1", "--out", b, "--sed", "2"], "unknown option '--sed' (did you mean '--seed'?)")):
    bad = subprocess.run([exe, "pack", *args], capture_output=True, text=True, timeout=30)
    check(bad.returncode == 1 and msg in bad.stderr, "bad arguments %s: exit 1 and '%s'" % (args, msg))

sys.exit(1 if failures else 0)
