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
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "qs_common"))
from qs_tools import check, links_damage_dissipation, read_steps, run, write_deck  # noqa: E402

exe, data, out = sys.argv[1:4]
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

# 2. Free stresses: the residual tolerance of those rows is 1e-10 k_N A eps_max
# / V ~ 1e-13 here; 1e-9 x peak leaves room and still catches a lost constraint.
free = np.max(np.abs(np.column_stack([s[k] for k in ("S_yy", "S_zz", "S_yz", "S_zx", "S_xy")])))
ok &= check("free stresses zero", free < 1e-9 * peak, f"max |S_free| = {free:.2e} (peak {peak:.3e})")

# 3. Energy.
E0 = np.concatenate([[0.0], E])
S0 = np.concatenate([[0.0], S])
W = float(np.sum(0.5 * (S0[1:] + S0[:-1]) * np.diff(E0)))
local = links_damage_dissipation(out, packing, KN, EPS0, EPSF)
stored = s["w_stored"][-1]
dis = s["dissipated"][-1]
ok &= check("stored energy small at the end", stored < 0.01 * W, f"w_stored = {stored:.3e}, W = {W:.6e}")
# steps.csv prints 13 significant digits; the free pairs add < 1e-9 x peak x strain.
rel = abs(dis + stored - W) / W
ok &= check("dissipated + stored = area under the curve", rel < 1e-7,
            f"dissipated = {dis:.9e}, stored = {stored:.3e}, W = {W:.9e}, rel. diff {rel:.1e}")
# The link integral uses 20001 points per link (converged to < 1e-6); the
# trapezoidal rule in the steps is the other side's quadrature error, 2 % as
# in qs_tension.
ok &= check("dissipated >= damage dissipation of the links", dis >= 0.98 * local,
            f"dissipated {dis:.6e}, sum A L D(kappa)/V = {local:.6e}")
sys.exit(0 if ok else 1)
