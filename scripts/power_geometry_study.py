#!/usr/bin/python3
"""E/k_N and nu of jammed packings with the sphere and the power facet geometry.

For each size distribution and seed one packing is made (`linkfem pack`), then
homogenized with `Links ratio I_R` (geometry sphere) and `Links geometry power`
for each k_S/k_N. Prints a markdown table of the means over the seeds (and the
spread) and writes every run to OUT/power_geometry.csv.

usage: power_geometry_study.py [--linkfem EXE] [--n N] [--seeds 1,2] [--ksr 0,0.25,0.5,1]
                               [--radii "equal;fuller 1 4"] [--ratio 1.05] [--out DIR]
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("failed: %s\n%s" % (" ".join(cmd), p.stderr[-2000:]))
    return p


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--linkfem", default="build/linkfem")
    ap.add_argument("--n", type=int, default=400)
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--ksr", default="0,0.25,0.5,1")
    ap.add_argument("--radii", default="equal;fuller 1 4", help="distributions separated by ';'")
    ap.add_argument("--ratio", type=float, default=1.05, help="I_R of the sphere geometry")
    ap.add_argument("--out", default="out/power_geometry")
    a = ap.parse_args()
    exe = os.path.abspath(a.linkfem)
    os.makedirs(a.out, exist_ok=True)
    seeds = [int(s) for s in a.seeds.split(",")]
    ksrs = [float(k) for k in a.ksr.split(",")]
    rows = []
    for radii in [r.strip() for r in a.radii.split(";")]:
        tag = radii.replace(" ", "_")
        for seed in seeds:
            pk = os.path.abspath(os.path.join(a.out, "p_%s_n%d_s%d.txt" % (tag, a.n, seed)))
            run([exe, "pack", "--n", str(a.n), "--seed", str(seed), "--radii", radii, "--out", pk, "--quiet"])
            for geometry in ("sphere", "power"):
                for ksr in ksrs:
                    name = "%s_s%d_%s_ksr%g" % (tag, seed, geometry, ksr)
                    links = "Links ratio %g material 1" % a.ratio if geometry == "sphere" else \
                        "Links geometry power material 1"
                    deck = os.path.join(a.out, name + ".in")
                    with open(deck, "w") as f:
                        f.write("Analysis homogenization\nPacking file \"%s\"\n%s\n"
                                "Material 1 LinkElastic kn 1.0 ks %g\n" % (pk, links, ksr))
                    outdir = os.path.join(a.out, name)
                    run([exe, deck, "-o", outdir, "--overwrite"])
                    with open(os.path.join(outdir, "homogenization.json")) as f:
                        r = json.load(f)
                    rows.append({"radii": radii, "seed": seed, "geometry": geometry, "ks_kn": ksr,
                                 "E_kn": r["E_avg"], "nu": r["nu_avg"], "n_links": r["n_links"],
                                 "links_per_particle": 2.0 * r["n_links"] / r["n_particles"],
                                 "phi": r["packing_fraction"]})
    with open(os.path.join(a.out, "power_geometry.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("| radii | geometry | k_S/k_N | E/k_N | nu | links per particle |")
    print("|---|---|---|---|---|---|")
    for radii in dict.fromkeys(r["radii"] for r in rows):
        for geometry in ("sphere", "power"):
            for ksr in ksrs:
                sel = [r for r in rows if r["radii"] == radii and r["geometry"] == geometry and r["ks_kn"] == ksr]
                e = [r["E_kn"] for r in sel]
                nu = [r["nu"] for r in sel]
                spread = lambda v: statistics.stdev(v) if len(v) > 1 else 0.0
                print("| %s | %s | %g | %.4f ± %.4f | %.4f ± %.4f | %.2f |" % (
                    radii, geometry, ksr, statistics.mean(e), spread(e), statistics.mean(nu), spread(nu),
                    statistics.mean(r["links_per_particle"] for r in sel)))


if __name__ == "__main__":
    main()
