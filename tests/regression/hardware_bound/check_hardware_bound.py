"""The hardware-bound block of homogenization.json (-linkfem_hardware_bound).

usage: check_hardware_bound.py LINKFEM PACKING OUTDIR

The YADE N = 400 cell with CG + GAMG (so that there are iterations to count):
- the SpMV's matrix has the entries a link graph implies, counted from the
  run's own particle and link counts: a 6 x 6 block per particle and two per
  link (the control node's rows add at most one block);
- the SpMV's bytes are those entries' values and column indices, a row
  pointer per row and the two vectors (PetscInt of 4 or 8 bytes);
- rates and ratios are the quotients of the numbers they name;
- a GAMG-preconditioned CG iteration costs a handful of SpMV (2-30, the upper
  bound times the load per core: the times are wall-clock);
- the reported peak memory leaves out the 192 MB triad arrays;
- without the option the block is absent.
"""
import json
import math
import os
import shutil
import subprocess
import sys

exe, packing, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)  # a fresh folder: linkfem refuses one holding a run
ok = True


def check(name, cond, detail):
    global ok
    print(("ok   " if cond else "FAIL ") + name + ": " + detail, flush=True)
    ok &= bool(cond)


def run(options, d):
    deck = os.path.join(out, "deck.in")
    os.makedirs(out, exist_ok=True)
    with open(deck, "w") as f:
        f.write(f'Analysis homogenization\nPacking file "{packing}"\nLinks ratio 1.05 material 1\n'
                "Material 1 LinkElastic kn 1 ks 0.25\n")
    p = subprocess.run([exe, deck, "-o", d, "-pc_type", "gamg", "-linkfem_count_modes", "0"] + options,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(p.stdout[-1500:])
    if p.returncode != 0:
        sys.exit(f"FAIL: exit code {p.returncode}")
    return json.load(open(os.path.join(d, "homogenization.json"))), p.stdout


j, log = run(["-linkfem_hardware_bound"], os.path.join(out, "on"))
h, t = j["hardware"], j["timings"]
check("all finite and positive", all(math.isfinite(v) and v > 0 for v in h.values()), str(h))
n, links = j["n_particles"], j["n_links"]
blocks = n + 2 * links
nz = h["spmv_matrix_nonzeros"]
check("entries of the link graph", 36 * blocks <= nz <= 36 * (blocks + 1), f"{nz:.0f} vs 36 x {blocks}")
rows = 6 * (n + 1)
bytes_ = h["spmv_bytes"]
check("SpMV bytes", any(abs(bytes_ - (nz * (8 + s) + rows * (s + 16))) < 1 for s in (4, 8)), f"{bytes_:.0f}")
check("SpMV rate", abs(h["spmv_GBps"] * 1e9 * h["spmv_s"] - bytes_) < 1e-9 * bytes_, f"{h['spmv_GBps']:.2f} GB/s")
check("fraction of the bound", abs(h["spmv_fraction_of_bound"] * h["triad_GBps"] - h["spmv_GBps"]) < 1e-12 * h["spmv_GBps"],
      f"{h['spmv_fraction_of_bound']:.3f} of {h['triad_GBps']:.1f} GB/s")
check("solves in SpMV", abs(h["solve_in_spmv"] * h["spmv_s"] - t["solve"]) < 1e-9 * t["solve"], f"{h['solve_in_spmv']:.0f}")
its = sum(j["iterations"])
# Both are wall-clock times: the solve's includes what the machine's other
# processes took from it, the best of 10 SpMV hardly any, so the upper bound
# grows with the runnable processes per core (37 was seen with ~3 per core).
load = max(1.0, os.getloadavg()[0] / (os.cpu_count() or 1))
check("per iteration", abs(h["spmv_per_iteration"] * its - h["solve_in_spmv"]) < 1e-9 * h["solve_in_spmv"]
      and 2 < h["spmv_per_iteration"] < 30 * load,
      f"{h['spmv_per_iteration']:.1f} SpMV per CG iteration ({its} iterations; bound 30 x load {load:.1f} per core)")
check("assembly bytes", any(abs(h["assembly_bytes"] - j["matrix_nonzeros"] * (8 + s)) < 1 for s in (4, 8)),
      f"{h['assembly_bytes']:.0f} for {j['matrix_nonzeros']:.0f} entries of K")
check("summary line", "hardware bound triad" in log and "of the bound" in log, "")
check("peak memory without the triad's arrays", j["memory"]["peak_rss_max_rank"] < 190,
      f"{j['memory']['peak_rss_max_rank']:.0f} MiB")
j0, _ = run([], os.path.join(out, "off"))
check("no block without the option", "hardware" not in j0, "")
if not ok:
    sys.exit("FAIL")
print("all checks passed")
