"""A forced step cut gives the same result as an uncut run with the same
steps: step 5 of a strain-controlled tension run (nominal increment 4e-5) is
rejected once, and the run goes on with half steps (grow_after is made too
large to grow back). The uncut run applies the same levels directly (4 steps
of 4e-5, then half steps). Stresses, energies and damage counts must agree to
1e-8 of the peak: the rejected attempt leaves no trace in the history or the
solution. (Against a run with the nominal steps the cut run differs by the
path dependence of the damage law under non-monotonic link strains, about
1e-5 of the peak here at first: that is discretisation, not the cut.)
usage: check_cut.py LINKFEM DATA_DIR OUT_DIR"""
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "qs_common"))
from qs_tools import check, read_steps, run, write_deck  # noqa: E402

exe, data, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)  # a fresh folder: linkfem refuses one holding a run


def case(name, extra, loads):
    deck = os.path.join(out, name + ".in")
    write_deck(deck, f"""Analysis quasistatic integration implicit control strain vtk_every -1 {extra}
Packing file "{os.path.join(data, 'yade_N100_s1.txt')}"
Links ratio 1.05 material 1
Material 1 LinkDamagePlastic kn 1 ks 0.25 eps0 1e-4 epsf 5e-4 c0 1
{loads}
Output dir "{out}/{name}"
""")
    run([exe, deck])
    return read_steps(os.path.join(out, name, "steps.csv"))


a = case("uncut", "", "Load uniaxial direction 1 0 0 strain 1.6e-4 steps 4\n"
                      "Load uniaxial direction 1 0 0 strain 4e-4 steps 12")
b = case("cut", "force_cut_step 5 grow_after 1000", "Load uniaxial direction 1 0 0 strain 4e-4 steps 10")
ok = check("the cut happened", b["cuts"].max() >= 1 and len(b["step"]) == len(a["step"]),
           f"{len(a['step'])} steps uncut, {len(b['step'])} with the cut")
peak = np.abs(a["S_load"]).max()
worst = 0.0
for e, sv in zip(a["E_load"], a["S_load"]):
    k = np.where(np.abs(b["E_load"] - e) <= 1e-15)[0]
    if len(k) != 1:
        ok = check("level reached", False, f"E_load {e:.6e} not in the cut run")
        continue
    worst = max(worst, abs(b["S_load"][k[0]] - sv) / peak)
ok &= check("same curve", worst <= 1e-8, f"max |dS| / peak = {worst:.2e}")
dw = np.abs(a["dissipated"] - b["dissipated"]).max() / a["dissipated"].max()
ok &= check("same dissipation", dw <= 1e-8, f"max |dD| / D_max = {dw:.2e}")
ok &= check("same damage", (a["n_damaged"] == b["n_damaged"]).all(), f"{int(a['n_damaged'][-1])} damaged at the end")
sys.exit(0 if ok else 1)
