#!/usr/bin/python3
"""Runs the first steps of examples/concrete/tension.in and shear.in and checks
them against the targets the example is calibrated to (E = 30 GPa, nu = 0.2,
f_t = 3 MPa; units MPa): E from the first tension step (S_xx / E_xx, the other
stresses free), G from the first shear step against E / (2 (1 + nu)), and the
peak of S_xx, reached by step 18, against f_t. 5 % each: the scatter of one
200-particle packing around the seed mean the calibration used.
usage: check.py LINKFEM SOURCE_DIR"""
import csv
import os
import shutil
import subprocess
import sys
import tempfile

exe, source = sys.argv[1:3]
out = tempfile.mkdtemp()
E_target, nu_target, ft_target = 30e3, 0.2, 3.0
failures = []


def check(ok, what):
    print(("ok     " if ok else "FAILED ") + what)
    if not ok:
        failures.append(what)


def run(case, steps):
    deck = os.path.join(source, "examples", "concrete", case + ".in")
    folder = os.path.join(out, case)
    r = subprocess.run([exe, deck, "-o", folder, "-linkfem_stop_after_step", str(steps)],
                       capture_output=True, text=True, timeout=50)
    check(r.returncode == 0, f"{case}.in runs {steps} steps (exit {r.returncode}){r.stderr[-400:]}")
    with open(os.path.join(folder, "steps.csv")) as f:
        return [{k: float(v) for k, v in row.items() if k != "control"} for row in csv.DictReader(f)]


t = run("tension", 18)
s = run("shear", 1)
E = t[0]["S_xx"] / t[0]["E_xx"]
G = s[0]["S_xy"] / s[0]["E_xy"]
G_target = E_target / (2 * (1 + nu_target))
peak = max(r["S_load"] for r in t)
check(abs(E / E_target - 1) < 0.05, f"E = {E:.0f} MPa within 5 % of {E_target:.0f}")
check(abs(G / G_target - 1) < 0.05, f"G = {G:.0f} MPa within 5 % of E/(2(1 + nu)) = {G_target:.0f}")
check(t[-1]["S_load"] < peak, f"past the peak by step {len(t)}: S_load {t[-1]['S_load']:.3f} < {peak:.3f}")
check(abs(peak / ft_target - 1) < 0.05, f"tensile strength {peak:.3f} MPa within 5 % of {ft_target}")
shutil.rmtree(out)
sys.exit(1 if failures else 0)
