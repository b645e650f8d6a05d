#!/usr/bin/env python3
"""SIGTERM during a quasi-static run (a batch system's time limit): the run ends
after the current step with exit status 128+15, a message naming the checkpoint,
and a checkpoint from which --restart finishes with the same curve as an
uninterrupted run. SIGHUP (a closed terminal) is handled the same way; with
checkpoint_every 0 the message says that there is no checkpoint (and none is
written).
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


def write_deck(path, extra=""):
    with open(path, "w") as f:
        f.write(f'Analysis quasistatic stop_ratio 0.5 vtk_every -1 {extra}\n'
                f'Packing file "{os.path.join(os.path.abspath(data), "yade_N100_s1.txt")}"\n'
                'Links ratio 1.05 material 1\n'
                'Material 1 LinkDamagePlastic kn 1.0 ks 0.25 eps0 1e-4 epsf 5e-4 c0 1e-2\n'
                'Load uniaxial direction 1 0 0 strain 2e-3 steps 50\n')


write_deck(deck)


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def interrupt(deck_path, folder, sig):
    """Run into folder, send sig after a few committed steps: (exit status, output)."""
    p = subprocess.Popen([exe, deck_path, "-o", folder], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    steps = os.path.join(folder, "steps.csv")
    t0 = time.time()
    while time.time() - t0 < 120:  # wait for a few committed steps
        if os.path.exists(steps) and len(rows(steps)) >= 3:
            break
        time.sleep(0.05)
    p.send_signal(sig)
    text = p.communicate()[0]
    return p.returncode, text


full, cut = os.path.join(out, "full"), os.path.join(out, "cut")
hup, none = os.path.join(out, "hup"), os.path.join(out, "none")
for d in (full, cut, hup, none):  # a previous run's steps.csv must not be mistaken for this one's
    shutil.rmtree(d, ignore_errors=True)
subprocess.run([exe, deck, "-o", full], check=True, stdout=subprocess.DEVNULL)

rc, text = interrupt(deck, cut, signal.SIGTERM)
steps = os.path.join(cut, "steps.csv")
fail = []
if rc != 128 + signal.SIGTERM:
    fail.append(f"exit status {rc}, expected {128 + signal.SIGTERM}")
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
rc, text = interrupt(deck, hup, signal.SIGHUP)
if rc != 128 + signal.SIGHUP or "interrupted by SIGHUP" not in text or "continue with: " not in text:
    fail.append(f"SIGHUP: exit status {rc}, expected {128 + signal.SIGHUP} and a message:\n" + text[-500:])
if not os.path.exists(os.path.join(hup, "checkpoint.h5")):
    fail.append("SIGHUP: no checkpoint written")
no_checkpoint = os.path.join(out, "no_checkpoint.in")
write_deck(no_checkpoint, "checkpoint_every 0")
rc, text = interrupt(no_checkpoint, none, signal.SIGTERM)
if rc != 128 + signal.SIGTERM or "no checkpoint (checkpoint_every 0)" not in text or "--restart" in text:
    fail.append("checkpoint_every 0: the message must say there is no checkpoint:\n" + text[-500:])
if os.path.exists(os.path.join(none, "checkpoint.h5")):
    fail.append("checkpoint_every 0: a checkpoint was written")
print(f"interrupted after {n_cut} steps; restarted run: {len(b)} rows, uninterrupted {len(a)}")
if fail:
    print("\n".join("FAIL: " + f for f in fail[:10]))
    sys.exit(1)
print("signal handling OK")
