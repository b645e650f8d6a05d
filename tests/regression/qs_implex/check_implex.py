"""IMPL-EX (integration implex) against the implicit integration, on uniaxial
tension of the YADE N = 100 cell through the peak to separation:
  - the IMPL-EX peak stress converges to the implicit one as the nominal step
    and implex_tolerance are halved twice (its error falls by at least 2.5 over
    the two halvings, and is below 1 % at the finest), a first-order scheme;
  - the dissipated energy at a common strain past the peak agrees with the
    implicit run's to 5 % at the finest step (IMPL-EX's damage lags: coarser
    steps dissipate less by then);
  - every step is solved in a few Newton iterations (the system is linear up to
    crack closure) and the run reaches separation (stop_ratio);
  - on 2 ranks the IMPL-EX curve (200 steps) is the serial one (same steps, 1e-8 of the peak).
usage: check_implex.py LINKFEM DATA_DIR OUT_DIR MPIEXEC..."""
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "qs_common"))
from qs_tools import check, read_steps, run, write_deck  # noqa: E402

exe, data, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)  # a fresh folder: linkfem refuses one holding a run
mpiexec = sys.argv[4:]


def tension(name, integration, steps, ranks=1, tolerance=0.01):
    deck = os.path.join(out, name + ".in")
    write_deck(deck, f"""Analysis quasistatic stop_ratio 0.05 vtk_every -1 checkpoint_every 0 integration {integration} implex_tolerance {tolerance}
Packing file "{os.path.join(data, 'yade_N100_s1.txt')}"
Links ratio 1.05 material 1
Material 1 LinkDamagePlastic kn 1 ks 0.25 eps0 1e-4 epsf 5e-4 c0 2e-4
Load uniaxial direction 1 0 0 strain 2e-3 steps {steps}
Output dir "{out}/{name}"
""")
    cmd = [exe, deck]
    if ranks > 1:
        cmd = mpiexec + ["-n", str(ranks)] + cmd
    run(cmd)
    return read_steps(os.path.join(out, name, "steps.csv"))


def dissipated_at(s, e):
    """Dissipated energy at driven strain e (the run's steps up to where E_load first passes e)."""
    k = int(np.argmax(s["E_load"] >= e))
    return float(np.interp(e, s["E_load"][: k + 1], s["dissipated"][: k + 1]))


ref = tension("implicit", "implicit", 200)
peak_ref = ref["S_load"].max()
e_common = 1.5 * ref["E_load"][int(np.argmax(ref["S_load"]))]  # well past the peak
ok = True
errors = []
runs = {}
for steps, tolerance in ((200, 0.01), (400, 0.005), (800, 0.0025)):
    s = runs[steps] = tension(f"implex{steps}", "implex", steps, tolerance=tolerance)
    err = abs(s["S_load"].max() - peak_ref) / peak_ref
    errors.append(err)
    print(f"implex, {steps} nominal steps: {len(s['step'])} steps, peak {s['S_load'].max():.6e} "
          f"(implicit {peak_ref:.6e}, error {err:.2e}), Newton its {int(s['snes_its'].sum())}")
    ok &= check(f"{steps} steps: a few Newton iterations per step", s["snes_its"].max() <= 6,
                f"at most {int(s['snes_its'].max())}")
    ok &= check(f"{steps} steps: separates", s["S_load"][-1] < 0.05 * s["S_load"].max(),
                f"end {s['S_load'][-1]:.3e}")
ok &= check("peak converges to the implicit one", errors[0] >= 2.5 * errors[2] and errors[1] < errors[0],
            f"errors {errors[0]:.2e}, {errors[1]:.2e}, {errors[2]:.2e}")
ok &= check("peak within 1 % at the finest step", errors[2] < 0.01, f"{errors[2]:.2e}")
d_ref, d_ix = dissipated_at(ref, e_common), dissipated_at(s, e_common)
ok &= check("dissipated energy past the peak", abs(d_ix - d_ref) <= 0.05 * d_ref,
            f"at E_load = {e_common:.3e}: {d_ix:.4e} vs implicit {d_ref:.4e}")

a = runs[200]
b = tension("implex200_np2", "implex", 200, ranks=2)
ok &= check("2 ranks: same number of steps", len(a["step"]) == len(b["step"]), f"{len(a['step'])} vs {len(b['step'])}")
if len(a["step"]) == len(b["step"]):
    ds = np.abs(a["S_load"] - b["S_load"]).max() / a["S_load"].max()
    ok &= check("2 ranks: same curve", ds <= 1e-8, f"max dS/peak = {ds:.1e}")
sys.exit(0 if ok else 1)
