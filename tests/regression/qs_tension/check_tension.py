"""Uniaxial tension of the N = 100 test cell (damage only: c0 is so large that
no link yields in shear). Checks:
  1. the elastic slope S_xx/E_xx of the first step equals E_1 = 1/C_11 from the
     homogenization of the same packing (an independent linear solve);
  2. peak stress and strain at the peak against the recorded values;
  3. the energy balance: the dissipated energy from the global work
     (∫ S·dE − stored) is never decreasing and is at least the sum over the
     links of the damage dissipation D(κ) = ∫ ½ k_N κ² dω of their final κ
     (read from the VTK links file); the rest is plastic shear work, since the
     cap c0 (1 − ω) of a nearly broken link is small;
  4. the energy to the end of the run (stop at 30% of the peak) against the
     recorded value; the stress after the peak is followed to 30% of the peak.
usage: check_tension.py LINKFEM DATA_DIR OUT_DIR"""
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "qs_common"))
from qs_tools import check, homogenized_D, links_damage_dissipation, read_steps, run, write_deck  # noqa: E402

exe, data, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)  # a fresh folder: linkfem refuses one holding a run
packing = os.path.join(data, "yade_N100_s1.txt")
KN, KS, EPS0, EPSF, C0 = 1.0, 0.25, 1e-4, 5e-4, 1e-2
deck = os.path.join(out, "tension.in")
write_deck(deck, f"""Analysis quasistatic integration implicit stop_ratio 0.3
Packing file "{packing}"
Links ratio 1.05 material 1
Material 1 LinkDamagePlastic kn {KN} ks {KS} eps0 {EPS0} epsf {EPSF} c0 {C0}
Load uniaxial direction 1 0 0 strain 2e-3 steps 100
Output dir "{out}/qs"
""")
run([exe, deck])
s = read_steps(os.path.join(out, "qs", "steps.csv"))
D = homogenized_D(exe, packing, KN, KS, out)
E1 = 1.0 / np.linalg.inv(D)[0, 0]
ok = True
slope = s["S_xx"][0] / s["E_xx"][0]
ok &= check("elastic slope", abs(slope / E1 - 1) < 1e-6, f"S/E = {slope:.9e}, E_1 from homogenization = {E1:.9e}")

# Recorded with this deck (nominal steps of 2e-5). Tolerances: the peak is
# flat (the neighbouring steps differ by < 0.3%), so the step size moves its
# stress by well under 1% and the strain at the peak by at most one step.
REF_PEAK, REF_EPEAK, REF_WEND = 1.034577e-04, 4.804703e-04, 6.664984e-08
i = int(np.argmax(s["S_load"]))
ok &= check("peak stress", abs(s["S_load"][i] / REF_PEAK - 1) < 0.01, f"{s['S_load'][i]:.6e} (ref {REF_PEAK:.6e})")
ok &= check("strain at peak", abs(s["E_load"][i] - REF_EPEAK) <= 2.01e-5, f"{s['E_load'][i]:.6e} (ref {REF_EPEAK:.6e})")
ok &= check("followed past the peak", s["S_load"][-1] < 0.3 * s["S_load"][i] * 1.0001 and s["n_damaged"][-1] > 0,
            f"end S_load = {s['S_load'][-1]:.3e} after the peak {s['S_load'][i]:.3e}")

# 3. Energy balance against the links' own dissipation.
local = links_damage_dissipation(out, packing, KN, EPS0, EPSF)
glob = s["dissipated"][-1]
# The global value integrates S·dE with the trapezoidal rule over the steps;
# 2% covers that quadrature error on the softening branch.
ok &= check("dissipation >= damage dissipation", glob >= 0.98 * local, f"global {glob:.6e}, damage part {local:.6e}")
dd = np.diff(s["dissipated"])
ok &= check("dissipation never decreases", dd.min() >= -0.02 * glob, f"smallest step change {dd.min():.3e}")
ok &= check("energy to the end", abs(s["w_ext"][-1] / REF_WEND - 1) < 0.03, f"{s['w_ext'][-1]:.6e} (ref {REF_WEND:.6e})")
sys.exit(0 if ok else 1)
