"""Loading, unloading, reloading of the N = 100 cell in uniaxial tension
(strain control). With damage and no new damage, the damaged cell is linear
and unloads along its secant to the origin. Checks:
  unloading: S_load / E_load constant (1e-6), dissipated energy and the number
    of damaged links unchanged;
  reloading up to the previous maximum strain: on the same secant, and the
    stress there equals the stress before unloading (1e-6 of it);
  beyond it, damage grows again.
usage: check_cycle.py LINKFEM DATA_DIR OUT_DIR"""
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "qs_common"))
from qs_tools import check, read_steps, run, write_deck  # noqa: E402

exe, data, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)  # a fresh folder: linkfem refuses one holding a run
deck = os.path.join(out, "cycle.in")
write_deck(deck, f"""Analysis quasistatic integration implicit control strain vtk_every -1
Packing file "{os.path.join(data, 'yade_N100_s1.txt')}"
Links ratio 1.05 material 1
Material 1 LinkDamagePlastic kn 1 ks 0.25 eps0 1e-4 epsf 5e-4 c0 1e-2
Load uniaxial direction 1 0 0 strain 4e-4 steps 20
Load uniaxial direction 1 0 0 strain 1e-4 steps 15
Load uniaxial direction 1 0 0 strain 6e-4 steps 25
Output dir "{out}/qs"
""")
run([exe, deck])
s = read_steps(os.path.join(out, "qs", "steps.csv"))
seg = s["segment"]
ok = True
i1 = np.where(seg == 1)[0][-1]
un = np.where(seg == 2)[0]
re = np.where(seg == 3)[0]
sec = s["S_load"][i1] / s["E_load"][i1]
r = s["S_load"][un] / s["E_load"][un]
ok &= check("unloading on the secant", np.abs(r / sec - 1).max() <= 1e-6, f"max |S/E / secant - 1| = {np.abs(r / sec - 1).max():.2e}")
ok &= check("no dissipation on unloading", np.abs(s["dissipated"][un] - s["dissipated"][i1]).max() <= 1e-6 * s["dissipated"][i1],
            f"dissipated {s['dissipated'][i1]:.6e} -> {s['dissipated'][un[-1]]:.6e}")
ok &= check("no new damage on unloading", (s["n_damaged"][un] == s["n_damaged"][i1]).all(), f"{int(s['n_damaged'][i1])} damaged")
below = re[s["E_load"][re] <= s["E_load"][i1] * (1 + 1e-12)]
r = s["S_load"][below] / s["E_load"][below]
ok &= check("reloading on the secant", np.abs(r / sec - 1).max() <= 1e-6, f"max |S/E / secant - 1| = {np.abs(r / sec - 1).max():.2e}")
j = below[-1]
ok &= check("reloading meets the unloading point", abs(s["S_load"][j] - s["S_load"][i1]) <= 1e-6 * s["S_load"][i1],
            f"S = {s['S_load'][j]:.9e} vs {s['S_load'][i1]:.9e} at E = {s['E_load'][j]:.3e}")
ok &= check("damage grows beyond", s["n_damaged"][re[-1]] > s["n_damaged"][i1], f"{int(s['n_damaged'][re[-1]])} damaged at the end")
sys.exit(0 if ok else 1)
