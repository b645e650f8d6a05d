"""Checkpoint/restart and the HDF5 results file of the quasi-static analysis,
on the tension deck of qs_tension (N = 100, LinkDamagePlastic) with coarser
steps (50) and a stop at 50% of the peak, so that the run goes past the peak
under dissipation control and the test stays short.
  1. results.h5 of the full run: /macro/E, /macro/S equal the steps.csv columns
     (printed with 13 digits: 1e-11 relative), the last step's link history
     against an independent count of damaged links (omega > 0) from steps.csv,
     the model tables (particle indices a permutation, link global ids a
     permutation, lengths = |x_j + shift*cell - x_i| recomputed from /nodes/x);
  2. a run stopped after step K (-linkfem_stop_after_step K, after the peak),
     continued with --restart OUTDIR/checkpoint.h5, that run killed (SIGKILL)
     half-way through the rest, and restarted again from the checkpoint left
     behind: steps.csv holds every row of the uninterrupted run, to 1e-10
     relative (in practice identical), and results.h5 all its steps;
     The .pvd collections and results.xmf (read by libXdmf3) of the
     restarted folder list the steps of both runs.
  3. scripts/h5_to_vtk.py: the VTK files it makes from results.h5, read with
     VTK's reader (python3-vtk9), hold the arrays of the VTK files the run
     wrote itself at its last step, by the same names, to 1e-8.
usage: check_restart.py LINKFEM DATA_DIR OUT_DIR"""
import csv
import os
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "qs_common"))
from qs_tools import check, run, write_deck  # noqa: E402

exe, data, out = sys.argv[1:4]
packing = os.path.join(data, "yade_N100_s1.txt")
deck = os.path.join(out, "tension.in")
write_deck(deck, f"""Analysis quasistatic stop_ratio 0.5 crack_picture 0
Packing file "{packing}"
Links ratio 1.05 material 1
Material 1 LinkDamagePlastic kn 1.0 ks 0.25 eps0 1e-4 epsf 5e-4 c0 1e-2
Load uniaxial direction 1 0 0 strain 2e-3 steps 50
Output dir "{out}/full"
""")


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def same_rows(a, b, tol=1e-10):
    """Largest relative difference over the numeric columns (inf when the row counts differ)."""
    if len(a) != len(b):
        return float("inf"), f"{len(a)} rows vs {len(b)}"
    worst, where = 0.0, ""
    for ra, rb in zip(a, b):
        for k in ra:
            if k in ("control", "snes_its", "ksp_its", "cuts"):
                if ra[k] != rb[k] and k == "control":
                    return float("inf"), f"step {ra['step']}: control {ra[k]} vs {rb[k]}"
                continue
            x, y = float(ra[k]), float(rb[k])
            d = abs(x - y) / max(abs(x), abs(y), 1e-300) if x != y else 0.0
            # columns that pass through zero: compare to the column's scale
            if d > tol and abs(x - y) < tol * 1e-3:
                d = 0.0
            if d > worst:
                worst, where = d, f"step {ra['step']} {k}: {x} vs {y}"
    return worst, where


for d in ("full", "stop"):
    shutil.rmtree(os.path.join(out, d), ignore_errors=True)
t0 = time.time()
full_log = run([exe, deck])
full = rows(os.path.join(out, "full", "steps.csv"))
n = len(full)
ok = check("full run", n > 20, f"{n} steps in {time.time() - t0:.1f} s")

# 1. The results file.
with h5py.File(os.path.join(out, "full", "results.h5"), "r") as f:
    last = int(f.attrs["last_step"])
    ok &= check("last_step", last == n, f"{last} (steps.csv: {n})")
    E = np.array([[float(r[f"E_{c}"]) for c in ("xx", "yy", "zz", "yz", "zx", "xy")] for r in full])
    S = np.array([[float(r[f"S_{c}"]) for c in ("xx", "yy", "zz", "yz", "zx", "xy")] for r in full])
    dE = np.abs(f["macro/E"][:] - E).max() / np.abs(E).max()
    dS = np.abs(f["macro/S"][:] - S).max() / np.abs(S).max()
    ok &= check("macro E, S = steps.csv", dE < 1e-11 and dS < 1e-11, f"max rel {dE:.1e}, {dS:.1e}")
    names = f["links"].attrs["history_names_1"].decode().split(",")
    h = f[f"steps/{n:06d}/history"][:]
    nd = int((h[:, names.index("omega")] > 0).sum())
    ok &= check("damaged links from history", nd == int(full[-1]["n_damaged"]), f"{nd} vs {full[-1]['n_damaged']}")
    pi, gid = f["nodes/particle_index"][:], f["links/global_id"][:]
    ok &= check("particle_index unique", len(set(pi)) == len(pi), f"{len(pi)} nodes")
    ok &= check("global_id a permutation", sorted(gid) == list(range(len(gid))), f"{len(gid)} links")
    x = f["nodes/x"][:]
    row = {p: i for i, p in enumerate(pi)}
    cell = f.attrs["cell"]
    ends, shift = f["links/particles"][:], f["links/shift"][:]
    L = np.linalg.norm(x[[row[p] for p in ends[:, 1]]] + shift * cell - x[[row[p] for p in ends[:, 0]]], axis=1)
    dL = np.abs(L - f["links/length"][:]).max()
    ok &= check("link lengths from nodes and shifts", dL < 1e-12 * cell.max(), f"max |dL| = {dL:.1e}")
    u = f[f"steps/{n:06d}/u"][:]
    ok &= check("u shape", u.shape == (len(pi), 6), str(u.shape))
    ok &= check("deck text", f.attrs["deck_text"].decode() == open(deck).read(), "provenance")

# 2. Stop after step K (past the peak), restart in the same folder; kill that
# restarted run while it runs (SIGKILL, at whatever point of a step it is) and
# restart again from the checkpoint it left behind.
peak = int(np.argmax([float(r["S_load"]) for r in full])) + 1
K = min(peak + 3, n - 4)
stop = os.path.join(out, "stop")
run([exe, deck, "-o", stop, "-linkfem_stop_after_step", str(K)])
part = rows(os.path.join(stop, "steps.csv"))
ok &= check("stopped", len(part) == K, f"{len(part)} steps, asked {K} (peak at step {peak})")
worst, where = same_rows(part, full[:K])
ok &= check("steps before the stop = full run", worst == 0, f"max rel diff {worst:.1e} {where}")
checkpoint = os.path.join(stop, "checkpoint.h5")
K2 = (K + n) // 2
p = subprocess.Popen([exe, deck, "-o", stop, "--restart", checkpoint], stdout=subprocess.DEVNULL,
                     stderr=subprocess.STDOUT)
steps_csv = os.path.join(stop, "steps.csv")
while p.poll() is None:  # kill once step K2 is in steps.csv (its checkpoint may be half written)
    if os.path.exists(steps_csv) and len(rows(steps_csv)) >= K2:
        p.send_signal(signal.SIGKILL)
        break
    time.sleep(0.02)
p.wait()
ok &= check("killed", p.returncode == -signal.SIGKILL, f"return code {p.returncode}")
with h5py.File(checkpoint, "r") as f:
    k = int(f["progress"].attrs["step"][0])
ok &= check("checkpoint readable after the kill", K < k <= K2, f"step {k} (killed at step {K2})")
restart_log = run([exe, deck, "-o", stop, "--restart", checkpoint])
worst, where = same_rows(rows(os.path.join(stop, "steps.csv")), full)
# The summary of a restarted run is that of the whole curve, whose peak came
# before the restart.
peak_line = [next(l for l in log.splitlines() if l.startswith("peak:")) for log in (full_log, restart_log)]
ok &= check("summary after the restart = full run's", peak_line[0] == peak_line[1], f"'{peak_line[1]}'")
ok &= check("stop, restart, kill, restart = full run", worst <= 1e-10, f"max rel diff {worst:.1e} {where}")
# The progress line counts the strain from the unloaded cell, not from where
# the restart began: its last state reads as the full run's.
progress = [[l.split(", its")[0] for l in log.splitlines() if l.startswith(f"step {n}: strain")][-1:]
            for log in (full_log, restart_log)]
ok &= check("progress after the restart = full run's", progress[0] and progress[0] == progress[1],
            f"'{progress[1][0] if progress[1] else None}'")
with h5py.File(os.path.join(stop, "results.h5"), "r") as f:
    dS = np.abs(f["macro/S"][:] - S).max() / np.abs(S).max() if f["macro/S"].shape == S.shape else float("inf")
    ok &= check("results.h5 of the restarted runs", int(f.attrs["last_step"]) == n and dS < 1e-11, f"rel {dS:.1e}")

# The VTK collections of the restarted folder list the stopped run's file
# (its last step, K) as well as the restart's (the last step).
import xml.etree.ElementTree as ET  # noqa: E402

for kind in ("particles", "facets"):
    listed = [int(d.get("timestep")) for d in ET.parse(os.path.join(stop, f"{kind}.pvd")).getroot().iter("DataSet")]
    ok &= check(f"{kind}.pvd covers the whole run", listed == [K, n], f"steps {listed}")
# results.xmf read by libXdmf3 (ParaView's XDMF library): every step of both
# runs, a step of the stopped run (K) with the damage results.h5 holds.
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "output_readers"))
import xdmf_library  # noqa: E402

series = xdmf_library.TimeSeries(os.path.join(stop, "results.xmf"))
times = [int(t) for t, _ in series.steps]
with h5py.File(os.path.join(stop, "results.h5"), "r") as f:
    dK = np.abs(series.steps[K - 1][1]["facets"].attribute("damage") - f[f"steps/{K:06d}/damage"][:]).max() \
        if times == list(range(1, n + 1)) else float("inf")
ok &= check("results.xmf covers the whole run", times == list(range(1, n + 1)) and dK == 0,
            f"{len(times)} times, {n} steps; damage at step {K} against results.h5: max diff {dK:.1e}")

# 3. VTK from the results file against the run's own VTK output, both read
# with VTK's own reader: the same arrays by name, equal to the printed digits.
import vtk  # noqa: E402  (python3-vtk9)
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402

subprocess.run([sys.executable, os.path.join(os.path.dirname(__file__), "..", "..", "..", "scripts", "h5_to_vtk.py"),
                os.path.join(out, "full", "results.h5"), str(n)], check=True)


def arrays(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    out = {"position": vtk_to_numpy(g.GetPoints().GetData())}
    for data in (g.GetPointData(), g.GetCellData()):
        for i in range(data.GetNumberOfArrays()):
            out[data.GetArrayName(i)] = vtk_to_numpy(data.GetArray(i))
    return out


for kind in ("particles", "facets"):
    mine = arrays(os.path.join(out, "full", "vtk_h5", f"{kind}_{n:06d}.vtu"))
    theirs = arrays(os.path.join(out, "full", "vtk", f"{kind}_{n:06d}.vtu"))
    ok &= check(f"h5_to_vtk {kind}: the run's array names", sorted(mine) == sorted(theirs),
                f"{sorted(mine)} / {sorted(theirs)}")
    for name in sorted(set(mine) & set(theirs)):
        a, b = mine[name].astype(float), theirs[name].astype(float)
        err = np.abs(a - b).max() / max(np.abs(b).max(), 1e-300) if a.shape == b.shape else float("inf")
        ok &= check(f"h5_to_vtk {kind} {name}", err < 1e-8, f"max diff / max = {err:.1e}")
sys.exit(0 if ok else 1)
