"""The quasi-static solver's defaults by size and its direct-factorisation
retry, on the 400-particle packing (2 406 DOFs, past the 1 206 up to which the
Jacobian is factorised directly):
 1. the default names the field split (GAMG on the particles), and its curve through the peak (steps 1-11 of the
    rotation study's tension deck: elastic, first damage at step 5, the peak
    at step 11) equals the curve with MUMPS LU to 1e-8 of the peak, with the
    same dissipation and the same damaged links;
 2. with GMRES limited to 10 iterations (GAMG needs ~40, the factorisation
    ~3) every step's linear solve fails with GAMG, is retried with the
    factorisation and passes; the retry is named once per step, which shows
    that GAMG is back for the next step; the curve is the LU one;
 3. the same with direct_retry 0: the steps are cut and the run gives up
    (exit 4), with no retry named.
usage: check_solver.py LINKFEM DATA_DIR OUT_DIR"""
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "qs_common"))
from qs_tools import check, read_steps, run, write_deck  # noqa: E402

exe, data, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)  # a fresh folder: linkfem refuses one holding a run


def case(name, extra_deck, options, steps, expect_rc=0):
    deck = os.path.join(out, name + ".in")
    write_deck(deck, f"""Analysis quasistatic integration implicit vtk_every 0 checkpoint_every 0 {extra_deck}
Packing file "{os.path.join(data, 'yade_N400_s1.txt')}"
Links ratio 1.05 material 1
Material 1 LinkDamagePlastic kn 1.0 ks 0.25 eps0 1e-4 epsf 5e-4 c0 2e-4
Load uniaxial angles 0 0 strain 3e-3 steps 150
Output dir "{out}/{name}"
""")
    log = run([exe, deck, "-linkfem_stop_after_step", str(steps)] + options, expect_rc)
    return log, read_steps(os.path.join(out, name, "steps.csv")) if expect_rc == 0 else None


def same_curve(label, a, b, n):
    peak = np.abs(a["S_load"][:n]).max()
    ds = np.abs(a["S_load"][:n] - b["S_load"][:n]).max() / peak
    # On elastic steps D is rounding of w_ext - w_stored: scale by 1e-3 of the work then.
    scale = max(np.abs(a["dissipated"][:n]).max(), 1e-3 * np.abs(a["w_ext"][:n]).max())
    dd = np.abs(a["dissipated"][:n] - b["dissipated"][:n]).max() / scale
    ok = check(label + ": same stresses", len(b["step"]) >= n and ds <= 1e-8, f"max |dS'| / peak = {ds:.2e}")
    ok &= check(label + ": same dissipation", dd <= 1e-8, f"max |dD| / D = {dd:.2e}")
    ok &= check(label + ": same damage", (a["n_damaged"][:n] == b["n_damaged"][:n]).all(),
                f"{int(a['n_damaged'][n - 1])} damaged links at step {n}")
    return ok


log_g, g = case("gamg", "", [], 11)
log_lu, lu = case("lu", "", ["-pc_type", "lu", "-pc_factor_mat_solver_type", "mumps"], 11)
ok = check("default is GAMG with the frame Schur complement", "gmres + GAMG, frame Schur complement" in log_g, "the solver line of the default run")
ok &= check("LU when asked", "gmres + lu" in log_lu, "the solver line of the -pc_type lu run")
ok &= check("through the peak", int(lu["n_damaged"][-1]) > 0 and lu["S_load"][-1] >= lu["S_load"][-2] - 1e-12,
            f"{int(lu['n_damaged'][-1])} damaged links at step 11")
ok &= same_curve("GAMG against LU", lu, g, 11)

log_r, r = case("retry", "", ["-ksp_max_it", "10"], 4)
n_retry = log_r.count("with a direct factorisation")
ok &= check("retried with the factorisation on every step", n_retry == 4, f"{n_retry} retries in 4 steps")
# Each retry names the failure of the iterative solve (GMRES stopped at 10
# iterations), not the reason the factorising KSP kept from its last step.
named = [l for l in log_r.splitlines() if "with a direct factorisation" in l]
ok &= check("each retry names the iterative failure", all("linear solver DIVERGED_ITS" in l for l in named),
            "; ".join(l.split("(")[1].split(")")[0] for l in named))
ok &= same_curve("retried against LU", lu, r, 4)

log_n, _ = case("no_retry", "direct_retry 0", ["-ksp_max_it", "10"], 4, expect_rc=4)
ok &= check("no retry when off", "direct factorisation" not in log_n and "cut: step 1" in log_n,
            "the first step is cut instead")
sys.exit(0 if ok else 1)
