"""Parallel HDF5 output: 2 ranks write one results.h5 collectively, each rank
its own node and link rows. Checks, on uniaxial tension of the N = 100 cell
into the first damage (before the peak, 10 steps):
  1. results.h5 of -n 2 against the serial one, rows matched by
     /nodes/particle_index and /links/global_id: every step's u (translations
     less their mean: the pinned particle differs with the partition, so u
     differs by a rigid translation) and link history, and the model tables,
     to 1e-9 of each array's largest value (the partitioned sums differ only
     in rounding, the Newton tolerance is 1e-10 of the force scale);
  2. a checkpoint written by 2 ranks (stopped after step 5) restarted on 1
     rank, one written by 1 rank restarted on 2, and one written and restarted
     on 2 (each rank reads only its own rows): steps.csv rows equal the
     serial run's to 1e-8 of the column's scale (strains: the largest |E|,
     stresses: the largest |S|, as the free stresses are zero to the solver
     tolerance).
usage: check_hdf5_mpi.py LINKFEM DATA_DIR OUT_DIR MPIEXEC..."""
import csv
import os
import shutil
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "qs_common"))
from qs_tools import check, run, write_deck  # noqa: E402

exe, data, out = sys.argv[1:4]
mpiexec = sys.argv[4:]
deck = os.path.join(out, "t.in")
write_deck(deck, f"""Analysis quasistatic vtk_every -1
Packing file "{os.path.join(data, 'yade_N100_s1.txt')}"
Links ratio 1.05 material 1
Material 1 LinkDamagePlastic kn 1 ks 0.25 eps0 1e-4 epsf 5e-4 c0 1e-2
Load uniaxial direction 1 0 0 strain 3e-4 steps 10
Output dir "{out}/np1"
""")
for d in ("np1", "np2", "r21", "r12", "r22"):
    shutil.rmtree(os.path.join(out, d), ignore_errors=True)
run([exe, deck, "-o", os.path.join(out, "np1")])
run(mpiexec + ["-n", "2", exe, deck, "-o", os.path.join(out, "np2")])

ok = True
with h5py.File(os.path.join(out, "np1", "results.h5"), "r") as a, h5py.File(os.path.join(out, "np2", "results.h5"), "r") as b:
    n = int(a.attrs["last_step"])
    ok &= check("same steps", n == int(b.attrs["last_step"]) and n >= 10, f"{n} vs {int(b.attrs['last_step'])}")
    pa, pb = a["nodes/particle_index"][:], b["nodes/particle_index"][:]
    ga, gb = a["links/global_id"][:], b["links/global_id"][:]
    rn = np.argsort(pb)[np.argsort(np.argsort(pa))]  # row of b for each row of a
    rl = np.argsort(gb)[np.argsort(np.argsort(ga))]
    ok &= check("same particles and links", (pb[rn] == pa).all() and (gb[rl] == ga).all(), f"{len(pa)} nodes, {len(ga)} links")
    ok &= check("node order differs between the runs (a real test of the matching)",
                not (pa == pb).all() or not (ga == gb).all(), "")
    for name, rows in (("nodes/x", rn), ("links/length", rl), ("links/area", rl), ("links/particles", rl)):
        ok &= check(f"model {name}", np.array_equal(a[name][:], b[name][:][rows]), "exact")
    worst = {"u": 0.0, "history": 0.0}
    for s in range(1, n + 1):
        for name, rows in (("u", rn), ("history", rl)):
            x, y = a[f"steps/{s:06d}/{name}"][:], b[f"steps/{s:06d}/{name}"][:][rows]
            if name == "u":
                x[:, :3] -= x[:, :3].mean(axis=0)
                y[:, :3] -= y[:, :3].mean(axis=0)
            worst[name] = max(worst[name], np.abs(x - y).max() / max(np.abs(x).max(), 1e-300))
    ok &= check("u of every step", worst["u"] < 1e-9, f"max diff / max = {worst['u']:.1e}")
    ok &= check("history of every step", worst["history"] < 1e-9, f"max diff / max = {worst['history']:.1e}")
    h = a[f"steps/{n:06d}/history"][:]
    ok &= check("damage in the last step", (h[:, 1] > 0).sum() > 0, f"{(h[:, 1] > 0).sum()} links with omega > 0")


SKIP = ("control", "snes_its", "ksp_its", "cuts")


def rows(path):
    with open(path) as f:
        return [[float(v) for k, v in r.items() if k not in SKIP] for r in csv.DictReader(f)]


ref = np.array(rows(os.path.join(out, "np1", "steps.csv")))
with open(os.path.join(out, "np1", "steps.csv")) as f:
    cols = [k for k in f.readline().strip().split(",") if k not in SKIP]
scale = np.maximum(np.abs(ref).max(axis=0), 1e-300)
for group in ("E_", "S_"):
    g = [i for i, c in enumerate(cols) if c.startswith(group)]
    scale[g] = scale[g].max()
# r22: the same partition, where each rank reads only its own rows of the checkpoint.
for name, first, second in (("r21", mpiexec + ["-n", "2"], []), ("r12", [], mpiexec + ["-n", "2"]),
                            ("r22", mpiexec + ["-n", "2"], mpiexec + ["-n", "2"])):
    d = os.path.join(out, name)
    run(first + [exe, deck, "-o", d, "-linkfem_stop_after_step", "5"])
    log = run(second + [exe, deck, "-o", d, "--restart", os.path.join(d, "checkpoint.h5")])
    own = "(each rank read its own rows)" in log
    ok &= check(f"restart {name[1]} -> {name[2]}: " + ("own rows only" if name == "r22" else "all rows"),
                own == (name == "r22"), "")
    got = np.array(rows(os.path.join(d, "steps.csv")))
    err = np.abs(got - ref).max(axis=0) / scale if got.shape == ref.shape else [float("inf")]
    ok &= check(f"restart {name[1]} ranks -> {name[2]} rank(s)", max(err) < 1e-8, f"max rel diff {max(err):.1e}")
sys.exit(0 if ok else 1)
