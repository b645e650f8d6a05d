#!/usr/bin/python3
"""The numbers of examples/concrete/README.md from the two runs' steps.csv:
E and G from the first step, the peaks, and the work per unit crack area
(the cell breaks on one crack plane: (1 0 0) of area C^2 in tension, (1 1 0) of
area sqrt(2) C^2 in shear, so the work per volume times C, or C / sqrt(2)).
Units of the decks: mm, MPa; energies per volume in MPa, per area in N/mm.
usage: summary.py [OUT]   (OUT: the folder holding tension/ and shear/; default out/ beside this file)"""
import csv
import math
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "out")
with open(os.path.join(here, "packing_R5mm.txt")) as f:
    C = float(f.readline().split()[2])  # '# cell C C C'


def rows(case):
    with open(os.path.join(out, case, "steps.csv")) as f:
        return [{k: float(v) for k, v in r.items() if k != "control"} for r in csv.DictReader(f)]


t, s = rows("tension"), rows("shear")
pt, ps = max(t, key=lambda r: r["S_load"]), max(s, key=lambda r: r["S_load"])
print(f"cell side C = {C:.2f} mm; tension {len(t)} steps, shear {len(s)} steps")
print(f"E = {t[0]['S_xx'] / t[0]['E_xx'] / 1e3:.1f} GPa (first step of tension)")
print(f"G = {s[0]['S_xy'] / s[0]['E_xy'] / 1e3:.1f} GPa (first step of shear)")
print(f"tensile strength {pt['S_load']:.2f} MPa at strain {pt['E_load']:.2g}")
print(f"shear strength {ps['S_load']:.2f} MPa at strain {ps['E_load']:.2g}")
print(f"tension: work per crack area {t[-1]['w_ext'] * C * 1e3:.0f} N/m, of it dissipated in the links "
      f"{t[-1]['w_links'] * C * 1e3:.0f} N/m; end at {t[-1]['S_load'] / pt['S_load']:.1%} of the peak")
print(f"shear: dissipated in the links per crack area {s[-1]['w_links'] * C / math.sqrt(2) * 1e3:.0f} N/m; "
      f"end at {s[-1]['S_load'] / ps['S_load']:.1%} of the peak")
