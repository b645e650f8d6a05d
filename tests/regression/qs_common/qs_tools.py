"""Helpers of the quasi-static regression cases: run linkfem, read steps.csv,
read the homogenization JSON. Only the standard library and numpy."""
import csv
import json
import os
import subprocess
import sys

import numpy as np


def run(cmd, expect_rc=0):
    print("+", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(p.stdout[-4000:])
    if p.returncode != expect_rc:
        sys.exit(f"FAIL: exit code {p.returncode}, expected {expect_rc}")
    return p.stdout


def write_deck(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def read_steps(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"FAIL: no steps in {path}")
    out = {}
    for k in rows[0]:
        try:
            out[k] = np.array([float(r[k]) for r in rows])
        except ValueError:  # a text column (e.g. control)
            out[k] = [r[k] for r in rows]
    return out


def homogenized_D(exe, packing, kn, ks, outdir):
    deck = os.path.join(outdir, "homog.in")
    write_deck(deck, f'Analysis homogenization\nPacking file "{packing}"\nLinks ratio 1.05 material 1\n'
                     f'Material 1 LinkElastic kn {kn} ks {ks}\nOutput dir "{outdir}/homog"\n')
    run([exe, deck])
    with open(os.path.join(outdir, "homog", "homogenization.json")) as f:
        j = json.load(f)
    return np.array(j["D"]) if "D" in j else np.array(j["D_e"])


def check(name, ok, detail):
    print(("ok   " if ok else "FAIL ") + name + ": " + detail, flush=True)
    return bool(ok)
