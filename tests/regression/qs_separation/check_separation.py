"""Uniaxial tension of the N = 100 test cell run to (near) complete separation
with the default solver settings (no damping, no dynamic relaxation), the
parameters of qs_tension (c0 = 1e-2). Checks:
  1. the run ends by itself (exit 0) with |S_load| < 2 % of its peak, after the
     peak and with damage present;
  2. mixed control: the five free stress components (the load frame is the
     global frame here: S_yy..S_xy) stayed at zero at every step;
  3. energy: the area under the driven curve, W = sum of trapezoids of
     S_load dE_load (computed here from steps.csv, the free pairs left out
     since their stresses are zero), equals the program's dissipated + stored
     energy at the end (its w_ext sums S.dE over all six pairs: equal when the
     free stresses are zero); at separation the stored energy is < 1 % of W,
     so the dissipated energy is the area under the curve; and it is at least
     the links' own damage dissipation sum_c A L D(kappa_c) / V with
     D(k) = int 1/2 k_N kappa^2 d omega of each link's final kappa (read from
     the VTK links file and integrated here; the rest is the plastic shear work
     of the nearly broken links, whose cap c0 (1 - omega) is small).
usage: check_separation.py LINKFEM DATA_DIR OUT_DIR"""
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
KN, KS, EPS0, EPSF, C0 = 1.0, 0.25, 1e-4, 5e-4, 1e-2
deck = os.path.join(out, "separation.in")
write_deck(deck, f"""Analysis quasistatic stop_ratio 0.02 vtk_every 0 checkpoint_every 0
Packing file "{packing}"
Links ratio 1.05 material 1
Material 1 LinkDamagePlastic kn {KN} ks {KS} eps0 {EPS0} epsf {EPSF} c0 {C0}
Load uniaxial direction 1 0 0 strain 4e-3 steps 100
Output dir "{out}/qs"
""")
if os.path.exists(os.path.join(out, "qs", "steps.csv")):
    os.remove(os.path.join(out, "qs", "steps.csv"))
run([exe, deck])
s = read_steps(os.path.join(out, "qs", "steps.csv"))
ok = True
S, E = s["S_load"], s["E_load"]
i = int(np.argmax(S))
peak = S[i]
ok &= check("separated", S[-1] < 0.02 * peak and i < len(S) - 1 and s["n_damaged"][-1] > 0,
            f"end S_load = {S[-1]:.3e} = {S[-1] / peak:.4f} x peak {peak:.4e} after {len(S)} steps")

# 2. Free stresses.
ok &= check_free_stresses_zero(s, peak)

# 3. Energy.
W = area_under_curve(s)
local = links_damage_dissipation(out, packing, KN, EPS0, EPSF)
stored = s["w_stored"][-1]
dis = s["dissipated"][-1]
ok &= check("stored energy small at the end", stored < 0.01 * W, f"w_stored = {stored:.3e}, W = {W:.6e}")
ok &= check_energy_balance(s, W)
# The link integral uses 20001 points per link (converged to < 1e-6); the
# trapezoidal rule in the steps is the other side's quadrature error, 2 % as
# in qs_tension.
ok &= check("dissipated >= damage dissipation of the links", dis >= 0.98 * local,
            f"dissipated {dis:.6e}, sum A L D(kappa)/V = {local:.6e}")
sys.exit(0 if ok else 1)
