"""Helpers of the quasi-static regression cases: run linkfem, read steps.csv,
read the homogenization JSON, the links' own damage dissipation from the last
VTK links file. Only the standard library and numpy."""
import csv
import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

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
    the exponential law (MODEL.md (34)): D(k) = int 1/2 k_N kappa^2 d omega,
    by the trapezoidal rule on `samples` points."""
    if k <= eps0:
        return 0.0
    x = np.linspace(eps0, k, samples)
    om = 1 - (eps0 / x) * np.exp(-(x - eps0) / epsf)
    y = 0.5 * kn * x * x * (1 - om) * (1 / x + 1 / epsf)  # 1/2 k_N kappa^2 d omega / d kappa
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))


def links_damage_dissipation(outdir, packing, kn, eps0, epsf):
    """sum over links A L D(kappa) / V at the last VTK links file of the run in
    outdir/qs/vtk (A = pi R^2 of the packing's first radius, V the cell volume)."""
    with open(packing) as f:
        C = [float(v) for v in f.readline().split()[2:5]]
        R = float(f.readline().split()[3])
    vtk = os.path.join(outdir, "qs", "vtk")
    last = sorted(v for v in os.listdir(vtk) if v.startswith("links"))[-1]
    root = ET.parse(os.path.join(vtk, last)).getroot()
    arrays = {a.get("Name"): np.array(a.text.split(), dtype=float) for a in root.iter("DataArray") if a.text}
    pts = arrays["position"].reshape(-1, 2, 3)
    L = np.linalg.norm(pts[:, 1] - pts[:, 0], axis=1)
    A = math.pi * R * R
    return sum(A * l * damage_dissipation(k, kn, eps0, epsf) for l, k in zip(L, arrays["kappa"])) / (C[0] * C[1] * C[2])
