#!/usr/bin/python3
"""The rotation study (docs/model.md §6; the study's figs. 18-21): runs
inputs/rotation_study.in for a set of load orientations (rotation about z of
the load against the cell) in uniaxial tension and in pure shear, and writes
  OUT/<mode>_<angle>/steps.csv (one stress-strain curve per orientation),
  OUT/summary.json (elastic slope, peak, strain at peak, post-peak energy, links
    broken, crack planes at the end (scripts/crack_planes.py) per case), and the PNGs
  FIGS/rotation_tension.png, FIGS/rotation_shear.png (curves, like figs. 18, 20),
  FIGS/rotation_damage_<mode>_<angle>.png (the broken facets at the end of the run,
    scripts/plot_crack.py, like figs. 19, 21) for the first and last angle;
  --suffix S names them rotation_tension<S>.png, ... (a second set, e.g. another N).
usage: plot_rotation_study.py --linkfem EXE [--out DIR] [--figures DIR] [--angles 0 15 30 45]
       [--packing FILE] [--steps N] [--tension-strain E] [--shear-strain G] [--stop-ratio R]
       [--suffix S] [--plot-only] [-j 2]
--plot-only draws from the runs already in OUT (each case's exit code read from
OUT/<mode>_<angle>/rc.txt) instead of running them."""
import argparse
import concurrent.futures as cf
import csv
import json
import os
import re
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import crack_planes  # noqa: E402  (scripts/crack_planes.py)
import plot_crack  # noqa: E402  (scripts/plot_crack.py)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def deck_text(mode, angle, packing, steps, strain, stop_ratio):
    with open(os.path.join(ROOT, "inputs", "rotation_study.in")) as f:
        text = f.read()
    text = text.replace('"packings/yade_N400.txt"', f'"{os.path.abspath(packing)}"')
    if stop_ratio is not None:
        text = re.sub(r"stop_ratio \S+", f"stop_ratio {stop_ratio:g}", text)
    load = (f"Load uniaxial angles {angle} 0 strain {strain[mode]:g} steps {steps}" if mode == "tension"
            else f"Load shear angle {angle} strain {strain[mode]:g} steps {steps}")
    return re.sub(r"^Load .*$", load, text, flags=re.M)


def run_case(exe, mode, angle, out, packing, steps, strain, stop_ratio):
    d = os.path.join(out, f"{mode}_{angle:g}")
    os.makedirs(d, exist_ok=True)
    deck = os.path.join(d, "case.in")
    with open(deck, "w") as f:
        f.write(deck_text(mode, angle, packing, steps, strain, stop_ratio))
    p = subprocess.run([exe, deck, "-o", d, "--overwrite"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    with open(os.path.join(d, "log.txt"), "w") as f:
        f.write(p.stdout)
    with open(os.path.join(d, "rc.txt"), "w") as f:
        f.write(f"rc={p.returncode}\n")
    return mode, angle, d, p.returncode


def earlier_case(mode, angle, out):
    d = os.path.join(out, f"{mode}_{angle:g}")
    with open(os.path.join(d, "rc.txt")) as f:
        return mode, angle, d, int(re.search(r"rc=(\d+)", f.read()).group(1))


def read_steps(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "control"}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--linkfem", help="the linkfem executable (not needed with --plot-only)")
    ap.add_argument("--out", default="out/rotation")
    ap.add_argument("--figures", default=os.path.join(ROOT, "docs", "figures"))
    ap.add_argument("--angles", type=float, nargs="+", default=[0, 15, 30, 45])
    ap.add_argument("--modes", nargs="+", default=["tension", "shear"])
    ap.add_argument("--packing", default=os.path.join(ROOT, "inputs", "packings", "yade_N400.txt"))
    ap.add_argument("--steps", type=int, default=75, help="nominal increments to the final strain")
    ap.add_argument("--tension-strain", type=float, default=1.5e-3, help="final driven strain in tension")
    ap.add_argument("--shear-strain", type=float, default=3e-3, help="final driven shear in shear")
    ap.add_argument("--stop-ratio", type=float, default=None, help="stop_ratio (default: the deck's, 0.2)")
    ap.add_argument("--suffix", default="", help="appended to the figures' names (rotation_tension<S>.png, ...)")
    ap.add_argument("--plot-only", action="store_true", help="draw from the runs already in OUT")
    ap.add_argument("-j", type=int, default=2)
    a = ap.parse_args()
    os.makedirs(a.figures, exist_ok=True)
    cases = [(m, ang) for m in a.modes for ang in a.angles]
    strain = {"tension": a.tension_strain, "shear": a.shear_strain}
    if a.plot_only:
        results = [earlier_case(m, ang, a.out) for m, ang in cases]
    else:
        with cf.ThreadPoolExecutor(a.j) as ex:
            results = list(ex.map(lambda c: run_case(a.linkfem, c[0], c[1], a.out, a.packing, a.steps, strain,
                                                     a.stop_ratio), cases))
    summary = {}
    cell = crack_planes.cell_of_packing(a.packing)
    for mode in a.modes:
        fig, ax = plt.subplots(figsize=(6, 4.2))
        for m, ang, d, rc in results:
            if m != mode or not os.path.exists(os.path.join(d, "steps.csv")):
                continue
            s = read_steps(os.path.join(d, "steps.csv"))
            i = int(np.argmax(s["S_load"]))
            summary[f"{mode}_{ang:g}"] = {
                "exit_code": rc, "steps": int(len(s["step"])),
                "elastic_slope": float(s["S_load"][0] / s["E_load"][0]),
                "peak_stress": float(s["S_load"][i]), "strain_at_peak": float(s["E_load"][i]),
                "energy_to_peak": float(s["w_ext"][i]),
                "post_peak_energy": float(s["w_ext"][-1] - s["w_ext"][i]),
                "end_stress_ratio": float(s["S_load"][-1] / s["S_load"][i]),
                "n_broken_end": int(s["n_broken"][-1]), "n_damaged_end": int(s["n_damaged"][-1]),
            }
            try:
                planes = crack_planes.find_crack_planes(
                    *crack_planes.read_links_h5(crack_planes.run_results(d))[:3], cell)
                summary[f"{mode}_{ang:g}"]["crack_planes"] = len(planes)
                summary[f"{mode}_{ang:g}"]["crack_plane_families"] = [
                    "({} {} {})".format(*p["family"]) for p in planes]
            except (OSError, KeyError):
                pass
            ax.plot(s["E_load"] * 1e3, s["S_load"] * 1e5, label=f"{ang:g}°")
        ax.set_xlabel("driven strain ε'  [1e-3]" if mode == "tension" else "driven shear γ'  [1e-3]")
        ax.set_ylabel("stress S'  [1e-5 k_N]")
        n = sum(1 for line in open(a.packing) if line.strip() and not line.startswith("#"))
        ax.set_title(f"{'uniaxial tension' if mode == 'tension' else 'pure shear'}, N = {n}, load rotated about z")
        ax.legend(title="angle")
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(a.figures, f"rotation_{mode}{a.suffix}.png"), dpi=120)
        plt.close(fig)
        for ang in (a.angles[0], a.angles[-1]):
            d = os.path.join(a.out, f"{mode}_{ang:g}")
            try:  # the broken facets folded into the cell, coloured by opening (scripts/plot_crack.py)
                plot_crack.plot(crack_planes.run_results(d),
                                out=os.path.join(a.figures, f"rotation_damage_{mode}_{ang:g}{a.suffix}.png"),
                                dpi=80, colours=128)  # 960 x 800, ~60 kB
            except (OSError, KeyError):
                continue
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    print(json.dumps(summary, indent=1))
    print("case          peak S'[1e-5]  post-peak w [1e-8]  end S'/peak  omega>0.99  crack planes  exit")
    for k, v in summary.items():
        print(f"{k:12s}  {v['peak_stress'] * 1e5:13.3f}  {v['post_peak_energy'] * 1e8:18.2f}  "
              f"{v['end_stress_ratio']:11.4f}  {v['n_broken_end']:10d}  "
              f"{v.get('crack_planes', '-')!s:>3} {' '.join(v.get('crack_plane_families', [])):9s}  {v['exit_code']}")
    return 0 if all(r[3] in (0, 4) for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
