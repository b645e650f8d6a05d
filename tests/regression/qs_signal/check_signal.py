#!/usr/bin/env python3
"""SIGTERM during a quasi-static run (a batch system's time limit): the run ends
after the current step with exit status 128+15, a message naming the checkpoint,
and a checkpoint from which --restart finishes with the same curve as an
uninterrupted run.
usage: check_signal.py LINKFEM DATA_DIR OUT_DIR
"""
import csv
import os
import shutil
import signal
import subprocess
import sys
import time

exe, data, out = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
deck = os.path.join(out, "tension.in")
with open(deck, "w") as f:
    f.write(f'Analysis quasistatic stop_ratio 0.5 vtk_every -1\n'
            f'Packing file "{os.path.join(os.path.abspath(data), "yade_N100_s1.txt")}"\n'
            'Links ratio 1.05 material 1\n'
            'Material 1 LinkDamagePlastic kn 1.0 ks 0.25 eps0 1e-4 epsf 5e-4 c0 1e-2\n'
            'Load uniaxial direction 1 0 0 strain 2e-3 steps 50\n')


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


full, cut = os.path.join(out, "full"), os.path.join(out, "cut")
for d in (full, cut):  # a previous run's steps.csv must not be mistaken for this one's
    shutil.rmtree(d, ignore_errors=True)
subprocess.run([exe, deck, "-o", full], check=True, stdout=subprocess.DEVNULL)

p = subprocess.Popen([exe, deck, "-o", cut], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
steps = os.path.join(cut, "steps.csv")
t0 = time.time()
while time.time() - t0 < 120:  # wait for a few committed steps
    if os.path.exists(steps) and len(rows(steps)) >= 3:
        break
    time.sleep(0.05)
p.send_signal(signal.SIGTERM)
text = p.communicate()[0]
fail = []
if p.returncode != 128 + signal.SIGTERM:
    fail.append(f"exit status {p.returncode}, expected {128 + signal.SIGTERM}")
if "interrupted by SIGTERM" not in text or "--restart" not in text:
    fail.append("no interruption message naming the checkpoint:\n" + text[-500:])
if not os.path.exists(os.path.join(cut, "checkpoint.h5")):
    fail.append("no checkpoint written")
n_cut = len(rows(steps))
subprocess.run([exe, deck, "-o", cut, "--restart", os.path.join(cut, "checkpoint.h5")], check=True,
               stdout=subprocess.DEVNULL)
a, b = rows(os.path.join(full, "steps.csv")), rows(steps)
if len(a) != len(b):
    fail.append(f"{len(b)} rows after restart, uninterrupted run has {len(a)}")
else:
    for ra, rb in zip(a, b):
        for k in ("E_load", "S_load", "dissipated"):
            x, y = float(ra[k]), float(rb[k])
            if abs(x - y) > 1e-10 * max(1e-30, abs(x)) + 1e-20:
                fail.append(f"step {ra['step']} {k}: {y} after restart, {x} uninterrupted")
print(f"interrupted after {n_cut} steps; restarted run: {len(b)} rows, uninterrupted {len(a)}")
if fail:
    print("\n".join("FAIL: " + f for f in fail[:10]))
    sys.exit(1)
print("signal handling OK")
