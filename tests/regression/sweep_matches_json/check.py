#!/usr/bin/python3
"""Every field of homogenization.json equals its column in the sweep CSV row of the
same (packing, I_R, k_S/k_N): scalars by name, vectors/matrices by index, timings
excluded (wall times differ run to run).  usage: check.py homogenization.json sweep.csv"""
import csv
import json
import sys

js = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
row = [r for r in rows if float(r["ratio"]) == 1.3 and float(r["ksr"]) == 0.25]
assert len(rows) == 4, f"expected 4 rows (2 I_R x 2 k_S/k_N), got {len(rows)}"
assert len(row) == 1, "no single row for I_R = 1.3, k_S/k_N = 0.25"
row = row[0]

pairs = {}
for k in ["E_avg", "nu_avg", "G_t", "n_particles", "n_input_particles", "n_links", "n_periodic_links",
          "n_rattlers", "n_links_removed", "n_two_link_particles", "zero_energy_modes", "packing_fraction",
          "volume", "sum_link_length_over_volume", "sum_area_length_over_volume"]:
    pairs[k] = (js[k], row[k])
for k in ["dE", "dnu", "dG", "delta"]:
    pairs[k] = (js["anisotropy"][k], row[k])
pairs["analytic_E"] = (js["analytic"]["E"], row["analytic_E"])
pairs["analytic_nu"] = (js["analytic"]["nu"], row["analytic_nu"])
for i in range(3):
    pairs[f"E{i+1}"] = (js["E"][i], row[f"E{i+1}"])
    pairs[["G23", "G31", "G12"][i]] = (js["G"][i], row[["G23", "G31", "G12"][i]])
    for j in range(3):
        if i != j:
            pairs[f"nu{i+1}{j+1}"] = (js["nu"][i][j], row[f"nu{i+1}{j+1}"])
for jk, ck in [("D", "D"), ("C", "C"), ("affine_D", "affine_D"), ("love_weber_D", "love_weber_D")]:
    for i in range(6):
        for j in range(6):
            pairs[f"{ck}{i+1}{j+1}"] = (js[jk][i][j], row[f"{ck}{i+1}{j+1}"])
for k in range(6):
    pairs[f"iterations{k+1}"] = (js["iterations"][k], row[f"iterations{k+1}"])

bad = []
for name, (a, b) in pairs.items():
    a, b = float(a), float(b)
    scale = max(abs(a), abs(b), 1e-300)
    # Same model, same solver: agreement to rounding; 1e-9 absolute for entries that are zero up to noise.
    if abs(a - b) > 1e-10 * scale and abs(a - b) > 1e-9 * abs(float(js["E_avg"])):
        bad.append(f"{name}: json {a!r} csv {b!r}")
assert row["solver"].replace(";", ",") == js["solver"], (row["solver"], js["solver"])
if bad:
    print("\n".join(bad))
    sys.exit(1)
print(f"{len(pairs)} fields agree")
