"""mpirun -np 2, 3 and 4 reproduce the serial stress-strain curve of uniaxial
tension (N = 100 cell, through the peak into the dissipation-controlled softening):
same steps, E_load and S_load equal to 1e-6 of the peak (solver tolerances;
the partitioned sums differ only in rounding). And on the N = 400 cell, whose
default solver is the field split (GAMG on the particles, LU on the frame
rows, split across the ranks): the first 11 steps (elastic, damage from
step 5, the peak at step 11) equal to 1e-8 of the peak, with the same damage.
usage: check_mpi.py LINKFEM DATA_DIR OUT_DIR MPIEXEC..."""
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "qs_common"))
from qs_tools import check, read_steps, run, write_deck  # noqa: E402

exe, data, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)  # a fresh folder: linkfem refuses one holding a run
mpiexec = sys.argv[4:]
deck = os.path.join(out, "mpi.in")
write_deck(deck, f"""Analysis quasistatic integration implicit stop_ratio 0.7 vtk_every -1
Packing file "{os.path.join(data, 'yade_N100_s1.txt')}"
Links ratio 1.05 material 1
Material 1 LinkDamagePlastic kn 1 ks 0.25 eps0 1e-4 epsf 5e-4 c0 2e-4
Load uniaxial direction 1 0 0 strain 1e-3 steps 50
Output dir "{out}/np1"
""")
run([exe, deck, "-o", os.path.join(out, "np1")])
a = read_steps(os.path.join(out, "np1", "steps.csv"))
peak = np.abs(a["S_load"]).max()
ok = check("past the peak", a["S_load"][-1] < 0.71 * peak, f"end {a['S_load'][-1]:.3e}, peak {peak:.3e}")
for ranks in (2, 3, 4):
    run(mpiexec + ["-n", str(ranks), exe, deck, "-o", os.path.join(out, f"np{ranks}")])
    b = read_steps(os.path.join(out, f"np{ranks}", "steps.csv"))
    n = min(len(a["step"]), len(b["step"]))
    ok &= check(f"{ranks} ranks: same number of steps", len(a["step"]) == len(b["step"]),
                f"{len(a['step'])} vs {len(b['step'])}")
    de = np.abs(a["E_load"][:n] - b["E_load"][:n]).max() / np.abs(a["E_load"]).max()
    ds = np.abs(a["S_load"][:n] - b["S_load"][:n]).max() / peak
    ok &= check(f"{ranks} ranks: same curve", de <= 1e-6 and ds <= 1e-6, f"max dE/E_max = {de:.1e}, dS/peak = {ds:.1e}")

deck = os.path.join(out, "split.in")
write_deck(deck, f"""Analysis quasistatic integration implicit vtk_every 0 checkpoint_every 0
Packing file "{os.path.join(data, 'yade_N400_s1.txt')}"
Links ratio 1.05 material 1
Material 1 LinkDamagePlastic kn 1.0 ks 0.25 eps0 1e-4 epsf 5e-4 c0 2e-4
Load uniaxial angles 0 0 strain 3e-3 steps 150
Output dir "{out}/split_np1"
""")
log1 = run([exe, deck, "-o", os.path.join(out, "split_np1"), "-linkfem_stop_after_step", "11"])
log2 = run(mpiexec + ["-n", "2", exe, deck, "-o", os.path.join(out, "split_np2"), "-linkfem_stop_after_step", "11"])
a = read_steps(os.path.join(out, "split_np1", "steps.csv"))
b = read_steps(os.path.join(out, "split_np2", "steps.csv"))
ok &= check("N = 400 uses the frame Schur complement", "frame Schur" in log1 and "frame Schur" in log2, "the solver lines")
ok &= check("N = 400: 11 steps each", len(a["step"]) == 11 and len(b["step"]) == 11,
            f"{len(a['step'])} vs {len(b['step'])}")
if len(a["step"]) == len(b["step"]) == 11:
    peak = np.abs(a["S_load"]).max()
    ds = np.abs(a["S_load"] - b["S_load"]).max() / peak
    ok &= check("N = 400: same curve", ds <= 1e-8, f"max dS/peak = {ds:.1e}")
    ok &= check("N = 400: same damage", (a["n_damaged"] == b["n_damaged"]).all() and a["n_damaged"][-1] > 0,
                f"{int(a['n_damaged'][-1])} damaged links at step 11")
sys.exit(0 if ok else 1)
