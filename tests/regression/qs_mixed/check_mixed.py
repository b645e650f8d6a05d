"""Mixed macroscopic control on the N = 100 cell, checked with tensor algebra
written here (independent of the code's Voigt rotation):
  uniaxial along d = (0.866, 0.5, 0), into the damaged range: at every step the
    stress tensor must be S d⊗d, i.e. |σ − (d·σ·d) d⊗d| <= 1e-6 |S_load|, and
    E_load = d·ε·d, S_load = d·σ·d;
  shear at 30° about z (d = (cos 30°, sin 30°, 0), n = (−sin 30°, cos 30°, 0)):
    σ = τ (d⊗n + n⊗d) with τ = d·σ·n = S_load and E_load = 2 d·ε·n;
  all six strains prescribed (elastic range): E equals the target and S = D_e E
    with D_e from the homogenization of the same packing.
usage: check_mixed.py LINKFEM DATA_DIR OUT_DIR"""
import math
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "qs_common"))
from qs_tools import check, homogenized_D, read_steps, run, write_deck  # noqa: E402

exe, data, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)  # a fresh folder: linkfem refuses one holding a run
packing = os.path.join(data, "yade_N100_s1.txt")
MAT = "Material 1 LinkDamagePlastic kn 1 ks 0.25 eps0 1e-4 epsf 5e-4 c0 2e-4"


def case(name, load):
    deck = os.path.join(out, name + ".in")
    write_deck(deck, f'Analysis quasistatic vtk_every -1\nPacking file "{packing}"\nLinks ratio 1.05 material 1\n'
                     f'{MAT}\n{load}\nOutput dir "{out}/{name}"\n')
    run([exe, deck])
    return read_steps(os.path.join(out, name, "steps.csv"))


def tensors(s, i):
    e = [s[k][i] for k in ("E_xx", "E_yy", "E_zz", "E_yz", "E_zx", "E_xy")]
    t = [s[k][i] for k in ("S_xx", "S_yy", "S_zz", "S_yz", "S_zx", "S_xy")]
    eps = np.array([[e[0], e[5] / 2, e[4] / 2], [e[5] / 2, e[1], e[3] / 2], [e[4] / 2, e[3] / 2, e[2]]])
    sig = np.array([[t[0], t[5], t[4]], [t[5], t[1], t[3]], [t[4], t[3], t[2]]])
    return eps, sig


ok = True
d = np.array([0.866, 0.5, 0.0])
d /= np.linalg.norm(d)
s = case("uniaxial", "Load uniaxial direction 0.866 0.5 0 strain 3e-4 steps 15")
worst = 0.0
for i in range(len(s["step"])):
    eps, sig = tensors(s, i)
    sl = d @ sig @ d
    worst = max(worst, np.linalg.norm(sig - sl * np.outer(d, d)) / abs(sl))
    ok &= abs(sl - s["S_load"][i]) <= 1e-9 * abs(sl) and abs(d @ eps @ d - s["E_load"][i]) <= 1e-12
ok &= check("uniaxial: free stresses zero", worst <= 1e-6, f"max |sigma - S d(x)d| / |S_load| = {worst:.2e}")
ok &= check("uniaxial: went inelastic", s["n_damaged"][-1] > 0, f"{int(s['n_damaged'][-1])} damaged links")

a = math.radians(30)
d = np.array([math.cos(a), math.sin(a), 0.0])
n = np.array([-math.sin(a), math.cos(a), 0.0])
s = case("shear", "Load shear angle 30 strain 6e-4 steps 12")
worst = 0.0
for i in range(len(s["step"])):
    eps, sig = tensors(s, i)
    tau = d @ sig @ n
    worst = max(worst, np.linalg.norm(sig - tau * (np.outer(d, n) + np.outer(n, d))) / abs(tau))
    ok &= abs(tau - s["S_load"][i]) <= 1e-9 * abs(tau) and abs(2 * d @ eps @ n - s["E_load"][i]) <= 1e-12
ok &= check("shear: free stresses zero", worst <= 1e-6, f"max |sigma - tau (d n + n d)| / |tau| = {worst:.2e}")

target = np.array([1.0, -0.5, 0.3, 0.2, -0.4, 0.6]) * 1e-5
s = case("strain", "Load strain strain " + " ".join(f"{v:.17g}" for v in target) + " steps 2")
D = homogenized_D(exe, packing, 1.0, 0.25, out)
E = np.array([s[k][-1] for k in ("E_xx", "E_yy", "E_zz", "E_yz", "E_zx", "E_xy")])
S = np.array([s[k][-1] for k in ("S_xx", "S_yy", "S_zz", "S_yz", "S_zx", "S_xy")])
ok &= check("strain: E reaches the target", np.abs(E - target).max() <= 1e-15, f"max |E - target| = {np.abs(E - target).max():.1e}")
rel = np.linalg.norm(S - D @ E) / np.linalg.norm(D @ E)
ok &= check("strain: S = D_e E", rel <= 1e-6, f"|S - D E| / |D E| = {rel:.2e}")
sys.exit(0 if ok else 1)
