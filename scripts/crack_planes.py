#!/usr/bin/python3
"""Count the crack planes of a periodic cell at the end of a quasi-static run
(MODEL.md §6: a periodic cell can crack only along lattice planes, those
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

usage: crack_planes.py RUN_DIR|links_NNNNNN.vtu (--packing FILE | --cell L [Ly Lz]) [--omega 0.9] [--json]
RUN_DIR: an output folder of `Analysis quasistatic` (its last vtk/links_*.vtu is read).
"""
import argparse
import itertools
import json
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

# The 13 lattice-plane families with indices in {-1, 0, 1}, one sign each:
# 3 face planes, 6 face diagonals, 4 body diagonals.
FAMILIES = [f for f in itertools.product((-1, 0, 1), repeat=3)
            if any(f) and next(v for v in f if v) > 0]


def read_links_vtu(path):
    """Link start points a, branch vectors b (end - start, through the periodic
    image) and omega from a links_*.vtu of the quasi-static analysis."""
    root = ET.parse(path).getroot()
    arrays = {d.get("Name"): np.array(d.text.split(), dtype=float) for d in root.iter("DataArray") if d.text}
    pts = arrays["position"].reshape(-1, 2, 3)
    return pts[:, 0, :], pts[:, 1, :] - pts[:, 0, :], arrays["omega"]


def last_links_file(run_dir):
    vtk = os.path.join(run_dir, "vtk")
    files = sorted(f for f in os.listdir(vtk) if f.startswith("links_") and f.endswith(".vtu"))
    if not files:
        raise FileNotFoundError(f"no vtk/links_*.vtu in {run_dir}")
    return os.path.join(vtk, files[-1])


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
    ap.add_argument("source", help="output folder of a quasi-static run, or a links_*.vtu")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--packing", help="packing file with the '# cell' line")
    g.add_argument("--cell", type=float, nargs="+", help="cell edge length(s)")
    ap.add_argument("--omega", type=float, default=0.9, help="damage above which a link counts (default 0.9)")
    ap.add_argument("--json", action="store_true")
    o = ap.parse_args(argv)
    cell = cell_of_packing(o.packing) if o.packing else np.resize(np.array(o.cell), 3)
    path = o.source if o.source.endswith(".vtu") else last_links_file(o.source)
    planes = find_crack_planes(*read_links_vtu(path), cell, omega_min=o.omega)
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
