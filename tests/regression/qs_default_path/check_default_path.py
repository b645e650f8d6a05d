#!/usr/bin/env python3
"""The default quasi-static path, with no solver option written:
  1. a cell generated here (linkfem pack --n 150 --seed 7, not in tests/data),
     uniaxial tension along x: the default picks IMPL-EX (every material has
     an IMPL-EX update, the summary says so), reaches separation with exit 0,
     keeps the five free macroscopic stresses at most 1e-8 of the peak at every
     committed step (the mixed control), and gives the peak stress within 1 %
     of the implicit integration's (integration implicit, which converges on
     this cell); the links' own work (w_links, the fracture energy) does not
     exceed w_ext - w_stored (to the 3 % of the trapezoidal sum in w_ext) and is within 5 %
     of the implicit run's at separation (the strain-driven path jumps past
     snap-backs that the implicit run follows under dissipation control);
  2. two cases of the rotation study on the N = 400 cell (tension at 45 deg,
     shear at 30 deg about z): exit 0 and the end reached, separated (below
     the stop ratio) or at the target strain.
usage: check_default_path.py LINKFEM DATA_DIR OUT_DIR"""
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "qs_common"))
from qs_tools import check, read_steps, run, write_deck  # noqa: E402

exe, data, out = (os.path.abspath(a) for a in sys.argv[1:4])
shutil.rmtree(out, ignore_errors=True)  # a fresh folder: linkfem refuses one holding a run
os.makedirs(out, exist_ok=True)
pack = os.path.join(out, "pack_n150_s7.txt")
run([exe, "pack", "--n", "150", "--seed", "7", "--out", pack, "--quiet"])
MAT = "Material 1 LinkDamagePlastic kn 1 ks 0.25 eps0 1e-4 epsf 5e-4 c0 2e-4"


def tension(name, extra):
    deck = os.path.join(out, name + ".in")
    write_deck(deck, f"""Analysis quasistatic stop_ratio 0.02 vtk_every -1 checkpoint_every 0 {extra}
Packing file "{pack}"
Links ratio 1.05 material 1
{MAT}
Load uniaxial direction 1 0 0 strain 3e-3 steps 150
Output dir "{out}/{name}"
""")
    text = run([exe, deck])
    return text, read_steps(os.path.join(out, name, "steps.csv"))


ok = True
text, s = tension("default", "")
ok &= check("default picks IMPL-EX and says why", "integration: implex (auto: every material" in text,
            next((l for l in text.splitlines() if l.startswith("integration:")), "no integration line"))
peak = s["S_load"].max()
ok &= check("separates", s["S_load"][-1] < 0.02 * peak and s["n_damaged"][-1] > 0,
            f"end {s['S_load'][-1] / peak:.4f} of the peak")
free = np.vstack([s[f"S_frame_{c}"] for c in ("yy", "zz", "yz", "zx", "xy")])
worst = np.abs(free).max() / peak
ok &= check("free stresses <= 1e-8 of the peak at every step", worst <= 1e-8, f"max {worst:.2e}")
# (w_ext is a trapezoidal sum over the committed states, which underestimates
# the work of steps whose stress drops steeply: a few per cent at most.)
excess = (s["w_links"] - s["dissipated"]).max() / s["dissipated"].max()
ok &= check("links' work <= w_ext - w_stored", excess <= 0.03,
            f"largest excess {excess:.1e} of the final dissipation; end {s['w_links'][-1]:.4e} vs {s['dissipated'][-1]:.4e}")

_, ref = tension("implicit", "integration implicit")
peak_ref = ref["S_load"].max()
err = abs(peak - peak_ref) / peak_ref
ok &= check("peak within 1 % of the implicit integration", err < 0.01, f"{peak:.6e} vs {peak_ref:.6e} ({err:.2e})")


g, g_ref = s["w_links"][-1], ref["w_links"][-1]
ok &= check("fracture energy at separation within 5 % of the implicit run's", abs(g - g_ref) <= 0.05 * g_ref,
            f"{g:.5e} vs {g_ref:.5e} ({g / g_ref - 1:+.3f})")

# Rotation study (inputs/rotation_study.in's material and cell).
for name, load in (("tension45", "uniaxial angles 45 0 strain 1.5e-3 steps 75"),
                   ("shear30", "shear angle 30 strain 3e-3 steps 100")):
    deck = os.path.join(out, name + ".in")
    write_deck(deck, f"""Analysis quasistatic stop_ratio 0.05 vtk_every -1 checkpoint_every 0
Packing file "{os.path.join(data, 'yade_N400_s1.txt')}"
Links ratio 1.05 material 1
{MAT}
Load {load}
Output dir "{out}/{name}"
""")
    text = run([exe, deck])
    r = read_steps(os.path.join(out, name, "steps.csv"))
    p = np.abs(r["S_load"]).max()
    end = abs(r["S_load"][-1]) / p
    ok &= check(f"{name}: the end reached", end < 0.05 or "stopped" not in text,
                f"end {end:.3f} of the peak after {len(r['step'])} steps")
sys.exit(0 if ok else 1)
