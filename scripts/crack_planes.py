#!/usr/bin/python3
"""Count the crack planes of a periodic cell at the end of a quasi-static run
(docs/model.md §6: a periodic cell can crack only along lattice planes, those
parallel to its faces or a few diagonal ones; a crack at another angle has to
continue through the periodic images).

A crack plane of the family (h, k, l) (Miller indices, each -1, 0 or 1) is the
surface phi(x) = h x/Lx + k y/Ly + l z/Lz = c (mod 1): closed in the periodic
cell, at spacing d = 1/|grad phi| from its parallel copies. A link from a to
a + b is cut by it when c lies between phi(a) and phi(a + b) (mod 1). The
candidate planes of every family pass through the midpoints of the strongly
damaged links (omega > 0.9 by default); a candidate is a crack plane when at
least `coverage` (default 1/2) of all the links it cuts are damaged: a crack
across the whole cell breaks about every link a plane through it cuts (fewer
where the crack is rough), while diffuse damage, a crack across part of the
cell, or a plane at an angle to the crack, cut mostly intact links (where
damage is widespread, the fraction must also be twice that of the whole
cell: at random, 30 % of the links damaged, one plane or another reaches
1/2 in a cell of 100 particles). The
candidate that cuts the most damaged links is counted, those links are set
aside, and the search is repeated on the rest until no candidate qualifies;
a second plane of the same family thus needs links of its own.

usage: crack_planes.py RUN_DIR|results.h5|facets_NNNNNN.vtu [--packing FILE | --cell L [Ly Lz]]
                       [--step K] [--omega 0.9] [--bands [MAX_INDEX]] [--json]
RUN_DIR: an output folder of `Analysis quasistatic` (its results.h5 is read).
results.h5: the run's HDF5 results (docs/hdf5.md), step K (default: the last);
the cell comes from the file. facets_NNNNNN.vtu (the run's VTK output) needs
the cell (--packing or --cell).

The plane search tries every damaged link's midpoint on every family: fine for
cells of 10^3-10^4 particles. For larger ones, --bands instead measures how the
damaged links' midpoints concentrate on each lattice family (h, k, l) with
indices up to MAX_INDEX (default 2): R = |mean of exp(2 pi i phi(midpoint))|,
1 when they all lie on planes of the family (one plane or its equally spaced
copies), ~1/sqrt(n) when they are spread out. Linear in the links.
"""
import argparse
import itertools
import json
import os
import sys

import numpy as np

# The 13 lattice-plane families with indices in {-1, 0, 1}, one sign each:
# 3 face planes, 6 face diagonals, 4 body diagonals.
FAMILIES = [f for f in itertools.product((-1, 0, 1), repeat=3)
            if any(f) and next(v for v in f if v) > 0]


def read_links_vtu(path):
    """Link start points a, branch vectors b (end - start, through the periodic
    image) and the damage from a facets_*.vtu of the quasi-static analysis
    (each facet polygon is centred at its link's midpoint; cell data normal,
    length, damage), read with VTK (python3-vtk9)."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    cd = g.GetCellData()
    if g.GetNumberOfCells() == 0 or cd.GetArray("damage") is None:
        raise OSError(f"{path}: not a facets file of the quasi-static analysis")
    pts = vtk_to_numpy(g.GetPoints().GetData()).astype(float).reshape(g.GetNumberOfCells(), -1, 3)
    b = vtk_to_numpy(cd.GetArray("normal")) * vtk_to_numpy(cd.GetArray("length"))[:, None]
    return pts.mean(axis=1) - 0.5 * b, b, vtk_to_numpy(cd.GetArray("damage"))


def run_results(run_dir):
    """The results.h5 of a quasi-static run's output folder."""
    path = os.path.join(run_dir, "results.h5")
    if not os.path.exists(path):
        raise FileNotFoundError(f"no results.h5 in {run_dir}")
    return path


def read_links_h5(path, step=None):
    """As read_links_vtu, from a results.h5 (docs/hdf5.md) at `step` (default:
    the last), and the cell. The damage is the file's per-step `damage` (what
    the material reports), or, in files without it, the history column omega."""
    import h5py
    with h5py.File(path, "r") as f:
        cell = np.array(f.attrs["cell"], dtype=float)
        step = int(f.attrs["last_step"]) if step is None else step
        x, ends, shift = f["nodes/x"][:], f["links/nodes"][:], f["links/shift"][:]  # ends: rows of nodes
        g = f[f"steps/{step:06d}"]
        if "damage" in g:
            omega = g["damage"][:]
        else:
            names = f["links"].attrs["history_names_1"]
            names = (names.decode() if isinstance(names, bytes) else str(names)).split(",")
            omega = g["history"][:, names.index("omega")]
    a = x[ends[:, 0]]
    return a, x[ends[:, 1]] + shift * cell - a, omega, cell, step


def damage_bands(a, b, omega, cell, omega_min=0.9, max_index=2):
    """Concentration of the damaged links' midpoints on each lattice family with
    primitive indices |h|, |k|, |l| <= max_index (one sign): a list of
    (R, family), largest R first (see the module text)."""
    a, b, omega, cell = (np.asarray(v, dtype=float) for v in (a, b, omega, cell))
    mid = (a + 0.5 * b)[omega > omega_min] / cell
    out = []
    for fam in itertools.product(range(-max_index, max_index + 1), repeat=3):
        if not any(fam) or next(v for v in fam if v) < 0 or np.gcd.reduce([abs(v) for v in fam if v]) != 1:
            continue
        phase = np.exp(2j * np.pi * (mid @ np.array(fam)))
        out.append((float(abs(phase.mean())) if len(mid) else 0.0, fam))
    return sorted(out, reverse=True)


def cell_of_packing(path):
    """The cell edge lengths from a packing file's '# cell Lx Ly Lz' line."""
    with open(path) as f:
        for line in f:
            if line.startswith("# cell"):
                return np.array([float(v) for v in line.split()[2:5]])
    raise ValueError(f"{path}: no '# cell' line")


def _cut_by_plane(phi_a, dphi, c):
    """Links whose segment phi_a .. phi_a + dphi crosses phi = c (mod 1)."""
    lo = np.minimum(phi_a, phi_a + dphi)
    hi = np.maximum(phi_a, phi_a + dphi)
    k = np.ceil(lo - c)  # the first integer shift of c at or above lo
    return c + k <= hi


def find_crack_planes(a, b, omega, cell, omega_min=0.9, coverage=0.5):
    """The crack planes, largest first: dicts with family (h, k, l), position
    (distance of the plane from the origin along its normal, in [0, d)),
    spacing d, links (damaged links the plane cuts, not counted before), cut
    (all links the plane cuts) and coverage = links / cut. a, b: link start
    points and branch vectors (n x 3), omega: damage per link, cell: edge
    lengths (3)."""
    a, b, omega, cell = (np.asarray(v, dtype=float) for v in (a, b, omega, cell))
    left = omega > omega_min
    # Against a background of damage everywhere, a plane must stand out: at
    # least twice the fraction of damaged links in the whole cell.
    need = max(coverage, 2.0 * np.count_nonzero(left) / max(len(left), 1))
    geometry = []
    for fam in FAMILIES:
        g = np.array(fam) / cell  # grad phi
        geometry.append((fam, 1.0 / np.linalg.norm(g), a @ g, b @ g))
    planes = []
    while left.any():
        best = None
        for fam, d, phi_a, dphi in geometry:
            # Candidate planes through the midpoints of the damaged links left.
            for c in np.unique(np.round((phi_a[left] + 0.5 * dphi[left]) % 1.0, 12)):
                cut = _cut_by_plane(phi_a, dphi, c)
                hits = cut & left
                n_hit, n_cut = int(np.count_nonzero(hits)), int(np.count_nonzero(cut))
                if n_cut == 0 or n_hit < need * n_cut:
                    continue
                if best is None or (n_hit, n_hit / n_cut) > (best["links"], best["coverage"]):
                    best = {"family": fam, "position": float(c * d), "spacing": float(d), "links": n_hit,
                            "cut": n_cut, "coverage": n_hit / n_cut, "members": hits}
        if best is None:
            break
        left &= ~best.pop("members")
        planes.append(best)
    return planes


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("source", help="output folder of a quasi-static run, its results.h5, or a facets_*.vtu")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--packing", help="packing file with the '# cell' line")
    g.add_argument("--cell", type=float, nargs="+", help="cell edge length(s)")
    ap.add_argument("--step", type=int, help="step of a results.h5 (default: the last)")
    ap.add_argument("--omega", type=float, default=0.9, help="damage above which a link counts (default 0.9)")
    ap.add_argument("--bands", type=int, nargs="?", const=2, metavar="MAX_INDEX",
                    help="report the damage concentration per lattice family instead of searching planes")
    ap.add_argument("--json", action="store_true")
    o = ap.parse_args(argv)
    if not o.source.endswith(".vtu"):
        source = o.source if o.source.endswith(".h5") else run_results(o.source)
        try:
            a, b, omega, cell, step = read_links_h5(source, o.step)
        except (OSError, KeyError, ValueError) as e:
            sys.exit(f"crack_planes.py: {source}: not a LinkFEM results file with step "
                     f"{o.step if o.step is not None else '(last)'} and the links' damage ({e})")
        path = f"{source} step {step}"
    else:
        if not (o.packing or o.cell):
            ap.error("the cell is needed: --packing FILE or --cell L [Ly Lz]")
        cell = cell_of_packing(o.packing) if o.packing else np.resize(np.array(o.cell), 3)
        path = o.source
        a, b, omega = read_links_vtu(path)
    if o.bands is not None:
        bands = damage_bands(a, b, omega, cell, o.omega, o.bands)
        n = int(np.count_nonzero(omega > o.omega))
        if o.json:
            print(json.dumps({"damaged_links": n, "bands": [{"family": f, "R": r} for r, f in bands]}, indent=1))
        else:
            print(f"{path}: {n} links with omega > {o.omega}; concentration R on lattice planes, highest first:")
            for r, f in bands[:6]:
                print(f"  ({f[0]:d} {f[1]:d} {f[2]:d}): R = {r:.3f}")
        return 0
    planes = find_crack_planes(a, b, omega, cell, omega_min=o.omega)
    if o.json:
        print(json.dumps({"crack_planes": len(planes), "planes": planes}, indent=1))
    else:
        print(f"{path}: {len(planes)} crack plane(s)")
        for p in planes:
            print(f"  ({p['family'][0]:d} {p['family'][1]:d} {p['family'][2]:d}) at {p['position']:.3f} of "
                  f"{p['spacing']:.3f}: {p['links']} damaged links, the plane cuts {p['cut']} "
                  f"(coverage {p['coverage']:.2f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
