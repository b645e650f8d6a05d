"""Uniaxial tension along x of the N = 100 test cell with the material of
inputs/rotation_study.in (c0 = 2e-4: the shear cap is small, the crack faces
slide), run with the default solver settings to the target strain 3e-3.
Before the secant retry (quasistatic_retry.cpp) this deck stopped at 2.8 % of
the peak with exit 4: near separation Newton cycles at the kinks of (34) and
along the slip of capped links, for every step size. Checks:
  1. exit 0, and the run ends with |S_load| < 3 % of its peak (measured: 1.6 %
     at the target strain), after the peak, with damage present;
  2. the secant retry was what got it there (solver.log names it), so the test
     fails if that retry is removed or never reached;
  3. mixed control: the five free stresses S_yy..S_xy stayed at zero at every
     step (a lost constraint shows at ~1e-6 x peak; the tolerance allows 1e-9);
  4. energy: the trapezoid of S_load dE_load from steps.csv equals the
     program's dissipated + stored energy (equal when the free stresses are
     zero), and the dissipated energy is at least the links' own damage
     dissipation sum A L D(kappa) / V of their final kappa (from the VTK file,
     integrated here; 2 %: the trapezoid rule in the steps).
usage: check_brittle.py LINKFEM DATA_DIR OUT_DIR"""
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "qs_common"))
from qs_tools import (area_under_curve, check, check_energy_balance, check_free_stresses_zero,  # noqa: E402
                      links_damage_dissipation, read_steps, run, write_deck)

exe, data, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)  # a fresh folder: linkfem refuses one holding a run
packing = os.path.join(data, "yade_N100_s1.txt")
KN, KS, EPS0, EPSF, C0 = 1.0, 0.25, 1e-4, 5e-4, 2e-4
deck = os.path.join(out, "brittle.in")
write_deck(deck, f"""Analysis quasistatic integration implicit stop_ratio 0.01 vtk_every 0 checkpoint_every 0
Packing file "{packing}"
Links ratio 1.05 material 1
Material 1 LinkDamagePlastic kn {KN} ks {KS} eps0 {EPS0} epsf {EPSF} c0 {C0}
Load uniaxial angles 0 0 strain 3e-3 steps 150
Output dir "{out}/qs"
""")
if os.path.exists(os.path.join(out, "qs", "steps.csv")):
    os.remove(os.path.join(out, "qs", "steps.csv"))
log = run([exe, deck])
s = read_steps(os.path.join(out, "qs", "steps.csv"))
ok = True
S, E = s["S_load"], s["E_load"]
i = int(np.argmax(S))
peak = S[i]
ok &= check("near separation", S[-1] < 0.03 * peak and i < len(S) - 1 and s["n_damaged"][-1] > 0,
            f"end S_load = {S[-1]:.3e} = {S[-1] / peak:.4f} x peak {peak:.4e} at E_load = {E[-1]:.4e}, "
            f"{len(S)} steps")
# stdout quotes the first notice of a step; solver.log holds every retry and cut.
with open(os.path.join(out, "qs", "solver.log")) as f:
    solver_log = f.read()
ok &= check("secant retry used", "with the secant Jacobian" in solver_log, "solver.log names the retry")
ok &= check_free_stresses_zero(s, peak)
ok &= check_energy_balance(s, area_under_curve(s))
dis = s["dissipated"][-1]
local = links_damage_dissipation(out, packing, KN, EPS0, EPSF)
ok &= check("dissipated >= damage dissipation of the links", dis >= 0.98 * local,
            f"dissipated {dis:.6e}, sum A L D(kappa)/V = {local:.6e}")
sys.exit(0 if ok else 1)
