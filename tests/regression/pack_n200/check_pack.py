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

# A Fuller grading (diameters 0.5 to 2, q = 0.5), checked from the file alone.
c = os.path.join(work, "pack_fuller.txt")
run = subprocess.run([exe, "pack", "--n", "200", "--seed", "3", "--radii", "fuller 0.5 2", "--out", c,
                      "--json", "--quiet"], capture_output=True, text=True, timeout=100)
check(run.returncode == 0, "linkfem pack --radii 'fuller 0.5 2' exits with 0 (stderr: %s)" % run.stderr.strip()[-300:])
rep = json.loads(run.stdout)
with open(c) as f:
    cell = np.array([float(v) for v in f.readline().split()[2:]])
data = np.loadtxt(c, comments="#")
x, r = data[:, :3], data[:, 3]
check(r.min() >= 0.25 and r.max() <= 1.0 and r.max() / r.min() > 3, "radii in [0.25, 1], size ratio %.2f" % (r.max() / r.min()))
phi = 4.0 / 3.0 * np.pi * np.sum(r ** 3) / np.prod(cell)
check(abs(phi - rep["phi"]) < 1e-9, "fuller: phi from the file %.10f = reported %.10f" % (phi, rep["phi"]))
classes = rep["size_classes"]
check(sum(k["count"] for k in classes) == 200 and abs(sum(k["phi"] for k in classes) - phi) < 1e-9,
      "fuller: the %d size classes hold the 200 particles and add up to phi" % len(classes))
d = x[:, None, :] - x[None, :, :]
d -= cell * np.round(d / cell)
ratio = np.sqrt((d ** 2).sum(-1))[iu] / (r[:, None] + r[None, :])[iu]
check(ratio.min() >= 1 - 0.5e-3 - 1e-12, "fuller: no overlap beyond 1e-3 R_ij (min d/(r_i + r_j) = %.8f)" % ratio.min())

for args, msg in ((["--radii", "gauss 1 2"], "pack: --radii: unknown distribution 'gauss'"),
                  (["--radii", "uniform 2 1"], "pack: --radii: uniform: rmin 2 is larger than rmax 1"),
                  (["--radii", "uniform -1 1"], "rmin must be positive and finite, got -1"),
                  (["--radii", "uniform 0.5 1", "--radius", "2"], "--radius and --radii exclude each other"),
                  (["--radii", "sieve " + os.path.join(work, "none.txt")], "cannot open")):
    bad = subprocess.run([exe, "pack", "--n", "200", "--seed", "1", "--out", b, *args], capture_output=True,
                         text=True, timeout=30)
    check(bad.returncode == 1 and msg in bad.stderr, "bad arguments %s: exit 1 and '%s'" % (args, msg))

sys.exit(1 if failures else 0)
