"""Helpers of the quasi-static regression cases: run linkfem, read steps.csv,
read the homogenization JSON, the links' own damage dissipation at the last
step of results.h5 (numpy, h5py)."""
import csv
import json
import os
import subprocess
import sys

import numpy as np


def run(cmd, expect_rc=0):
    print("+", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(p.stdout[-4000:])
    if p.returncode != expect_rc:
        sys.exit(f"FAIL: exit code {p.returncode}, expected {expect_rc}")
    return p.stdout


def write_deck(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def read_steps(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"FAIL: no steps in {path}")
    out = {}
    for k in rows[0]:
        try:
            out[k] = np.array([float(r[k]) for r in rows])
        except ValueError:  # a text column (e.g. control)
            out[k] = [r[k] for r in rows]
    return out


def homogenized_D(exe, packing, kn, ks, outdir):
    deck = os.path.join(outdir, "homog.in")
    write_deck(deck, f'Analysis homogenization\nPacking file "{packing}"\nLinks ratio 1.05 material 1\n'
                     f'Material 1 LinkElastic kn {kn} ks {ks}\nOutput dir "{outdir}/homog"\n')
    run([exe, deck])
    with open(os.path.join(outdir, "homog", "homogenization.json")) as f:
        j = json.load(f)
    return np.array(j["D"]) if "D" in j else np.array(j["D_e"])


def check(name, ok, detail):
    print(("ok   " if ok else "FAIL ") + name + ": " + detail, flush=True)
    return bool(ok)


def check_free_stresses_zero(s, peak):
    """Mixed control along x: S_yy..S_xy stayed at zero at every step. Their
    residual tolerance is ~1e-13 here; 1e-9 x peak leaves room and still
    catches a lost constraint (~1e-6 x peak)."""
    free = np.max(np.abs(np.column_stack([s[k] for k in ("S_yy", "S_zz", "S_yz", "S_zx", "S_xy")])))
    return check("free stresses zero", free < 1e-9 * peak, f"max |S_free| = {free:.2e} (peak {peak:.3e})")


def area_under_curve(s):
    """W = trapezoid sum of S_load dE_load from the origin over steps.csv (the
    free pairs left out: their stresses are zero)."""
    E0 = np.concatenate([[0.0], s["E_load"]])
    S0 = np.concatenate([[0.0], s["S_load"]])
    return float(np.sum(0.5 * (S0[1:] + S0[:-1]) * np.diff(E0)))


def check_energy_balance(s, W):
    """The program's dissipated + stored energy at the end equals W (its w_ext
    sums S.dE over all six pairs: equal when the free stresses are zero);
    steps.csv prints 13 significant digits."""
    stored, dis = s["w_stored"][-1], s["dissipated"][-1]
    rel = abs(dis + stored - W) / W
    return check("dissipated + stored = area under the curve", rel < 1e-7,
                 f"dissipated = {dis:.9e}, stored = {stored:.3e}, W = {W:.9e}, rel. diff {rel:.1e}")


def damage_dissipation(k, kn, eps0, epsf, samples=20001):
    """Energy per unit volume a link dissipates by damage up to kappa = k under
    the exponential law (docs/model.md (34)): D(k) = int 1/2 k_N kappa^2 d omega,
    by the trapezoidal rule on `samples` points."""
    if k <= eps0:
        return 0.0
    x = np.linspace(eps0, k, samples)
    om = 1 - (eps0 / x) * np.exp(-(x - eps0) / epsf)
    y = 0.5 * kn * x * x * (1 - om) * (1 / x + 1 / epsf)  # 1/2 k_N kappa^2 d omega / d kappa
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))


def links_damage_dissipation(outdir, packing, kn, eps0, epsf, history="kappa"):
    """sum over links A L D(kappa) / V at the last step of the run's
    outdir/qs/results.h5 (kappa: the history column named `history`; A, L and V
    from the file)."""
    import h5py
    with h5py.File(os.path.join(outdir, "qs", "results.h5"), "r") as f:
        names = f["links"].attrs["history_names_1"]
        names = (names.decode() if isinstance(names, bytes) else str(names)).split(",")
        kappa = f[f"steps/{int(f.attrs['last_step']):06d}/history"][:, names.index(history)]
        A, L, V = f["links/area"][:], f["links/length"][:], float(f.attrs["volume"][0])
    return sum(a * l * damage_dissipation(k, kn, eps0, epsf) for a, l, k in zip(A, L, kappa)) / V
