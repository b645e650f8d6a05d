#!/usr/bin/python3
"""VTK XML files from a quasi-static results.h5 (layout: docs/hdf5.md), after
the run: OUTDIR/vtk_h5/particles_NNNNNN.vtu (points at the reference positions,
point data displacement, rotation, radius) and links_NNNNNN.vtu (one line per
link from x_i to its periodic image of x_j, cell data: the link's history
variables and its length and area), plus particles.pvd and links.pvd.
usage: h5_to_vtk.py RESULTS.h5 [STEP ...]   (default: every step)"""
import os
import sys

import h5py
import numpy as np


def data_array(f, name, a):
    a = np.asarray(a, dtype=float)
    comps = 1 if a.ndim == 1 else a.shape[1]
    f.write(f'<DataArray type="Float64" Name="{name}" NumberOfComponents="{comps}" format="ascii">\n')
    np.savetxt(f, a.reshape(len(a), -1), fmt="%.17g")
    f.write("</DataArray>\n")


def cells(f, n, per, vtk_type):
    f.write('<Cells>\n<DataArray type="Int64" Name="connectivity" format="ascii">\n')
    np.savetxt(f, np.arange(n * per).reshape(n, per), fmt="%d")
    f.write('</DataArray>\n<DataArray type="Int64" Name="offsets" format="ascii">\n')
    np.savetxt(f, per * np.arange(1, n + 1), fmt="%d")
    f.write('</DataArray>\n<DataArray type="UInt8" Name="types" format="ascii">\n')
    np.savetxt(f, np.full(n, vtk_type), fmt="%d")
    f.write("</DataArray>\n</Cells>\n")


def header(f, npts, ncells):
    f.write('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1">\n<UnstructuredGrid>\n'
            f'<Piece NumberOfPoints="{npts}" NumberOfCells="{ncells}">\n')


def pvd(path, entries):
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n<Collection>\n')
        for step, name in entries:
            f.write(f'<DataSet timestep="{step}" file="{name}"/>\n')
        f.write("</Collection>\n</VTKFile>\n")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    out = os.path.join(os.path.dirname(os.path.abspath(path)), "vtk_h5")
    os.makedirs(out, exist_ok=True)
    with h5py.File(path, "r") as h:
        last = int(h.attrs["last_step"])
        steps = [int(s) for s in sys.argv[2:]] or [int(k) for k in h["steps"] if int(k) <= last]
        x, rad, pi = h["nodes/x"][:], h["nodes/radius"][:], h["nodes/particle_index"][:]
        cell = h.attrs["cell"]
        ends, shift = h["links/nodes"][:], h["links/shift"][:]
        mat = h["links/material_id"][:]
        names = {}
        for k, v in h["links"].attrs.items():
            if k.startswith("history_names_"):
                names[int(k.split("_")[-1])] = [n for n in v.decode().split(",") if n]
        all_names = sorted({n for v in names.values() for n in v})
        xa, xb = x[ends[:, 0]], x[ends[:, 1]] + shift * cell
        lines = np.empty((2 * len(xa), 3))
        lines[0::2], lines[1::2] = xa, xb
        pents, lents = [], []
        for s in steps:
            g = h[f"steps/{s:06d}"]
            u, hist = g["u"][:], g["history"][:]
            pname, lname = f"particles_{s:06d}.vtu", f"links_{s:06d}.vtu"
            with open(os.path.join(out, pname), "w") as f:
                header(f, len(x), len(x))
                f.write("<Points>\n")
                data_array(f, "position", x)
                f.write('</Points>\n<PointData Vectors="displacement">\n')
                data_array(f, "displacement", u[:, :3])
                data_array(f, "rotation", u[:, 3:])
                data_array(f, "radius", rad)
                data_array(f, "particle_index", pi)
                f.write("</PointData>\n")
                cells(f, len(x), 1, 1)
                f.write("</Piece>\n</UnstructuredGrid>\n</VTKFile>\n")
            with open(os.path.join(out, lname), "w") as f:
                header(f, len(lines), len(xa))
                f.write("<Points>\n")
                data_array(f, "position", lines)
                f.write("</Points>\n<CellData>\n")
                for n in all_names:  # a link whose material lacks the variable gets 0
                    col = np.zeros(len(xa))
                    for mid, nl in names.items():
                        if n in nl:
                            sel = mat == mid
                            col[sel] = hist[sel, nl.index(n)]
                    data_array(f, n, col)
                data_array(f, "length", h["links/length"][:])
                data_array(f, "area", h["links/area"][:])
                data_array(f, "periodic", np.abs(shift).sum(axis=1) > 0)
                f.write("</CellData>\n")
                cells(f, len(xa), 2, 3)
                f.write("</Piece>\n</UnstructuredGrid>\n</VTKFile>\n")
            pents.append((s, "vtk_h5/" + pname))
            lents.append((s, "vtk_h5/" + lname))
    base = os.path.dirname(out)
    pvd(os.path.join(base, "particles_h5.pvd"), pents)
    pvd(os.path.join(base, "links_h5.pvd"), lents)
    print(f"wrote {len(steps)} step(s) to {out}")


if __name__ == "__main__":
    main()
