#!/usr/bin/python3
"""VTK XML files from a quasi-static results.h5 (layout: docs/hdf5.md), after
the run, with the arrays the run's own VTK output has (docs/hdf5.md "VTK"):
OUTDIR/vtk_h5/particles_NNNNNN.vtu (points at the reference positions; point
data displacement, rotation, radius, particle_index) and facets_NNNNNN.vtu
(each link's facet polygon; cell data damage, broken, opening, sliding,
stress, normal, periodic, image, area, length, link_id and every history
variable by its name), plus particles_h5.pvd and facets_h5.pvd. Binary
appended data, zlib-compressed.
usage: h5_to_vtk.py RESULTS.h5 [STEP ...]   (default: every step)"""
import os
import sys
import zlib

import h5py
import numpy as np

BLOCK = 1 << 16
TYPES = {np.dtype("float32"): "Float32", np.dtype("float64"): "Float64", np.dtype("int32"): "Int32",
         np.dtype("int64"): "Int64", np.dtype("uint8"): "UInt8"}


def encode(a):
    """vtkZLibDataCompressor blocks with UInt64 headers."""
    raw = np.ascontiguousarray(a).tobytes()
    blocks = [zlib.compress(raw[i:i + BLOCK], 1) for i in range(0, len(raw), BLOCK)]
    last = len(raw) - (len(blocks) - 1) * BLOCK if blocks else 0
    head = np.array([len(blocks), BLOCK, last] + [len(b) for b in blocks], dtype="<u8").tobytes()
    return head + b"".join(blocks)


def write_vtu(path, points, point_data, cell_data, per_cell, vtk_type):
    """points: n x 3; *_data: (name, array) lists; cells of `per_cell` consecutive points."""
    n_cells = len(points) // per_cell
    conn = np.arange(len(points), dtype=np.int64)
    offs = per_cell * np.arange(1, n_cells + 1, dtype=np.int64)
    types = np.full(n_cells, vtk_type, dtype=np.uint8)
    blobs, xml = [], []
    offset = 0

    def array(name, a):
        nonlocal offset
        a = np.asarray(a)
        comps = 1 if a.ndim == 1 else a.shape[1]
        xml.append(f'<DataArray type="{TYPES[a.dtype]}" Name="{name}" NumberOfComponents="{comps}" '
                   f'format="appended" offset="{offset}"/>\n')
        blobs.append(encode(a))
        offset += len(blobs[-1])

    xml.append("<Points>\n")
    array("position", points)
    xml.append("</Points>\n<PointData>\n")
    for n, a in point_data:
        array(n, a)
    xml.append("</PointData>\n<CellData>\n")
    for n, a in cell_data:
        array(n, a)
    xml.append("</CellData>\n<Cells>\n")
    array("connectivity", conn)
    array("offsets", offs)
    array("types", types)
    xml.append("</Cells>\n")
    with open(path, "wb") as f:
        f.write(('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" '
                 'header_type="UInt64" compressor="vtkZLibDataCompressor">\n<UnstructuredGrid>\n'
                 f'<Piece NumberOfPoints="{len(points)}" NumberOfCells="{n_cells}">\n').encode())
        f.write("".join(xml).encode())
        f.write(b'</Piece>\n</UnstructuredGrid>\n<AppendedData encoding="raw">\n_')
        for b in blobs:
            f.write(b)
        f.write(b"\n</AppendedData>\n</VTKFile>\n")


def pvd(path, entries):
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n<Collection>\n')
        for step, name in entries:
            f.write(f'<DataSet timestep="{step}" part="0" file="{name}"/>\n')
        f.write("</Collection>\n</VTKFile>\n")


def history_columns(h, n_links):
    """(name, column of /steps/*/history, links that have it) for every history
    variable name of the deck's materials (a link whose material lacks it gets 0)."""
    mat = h["links/material_id"][:]
    names = {}
    for k, v in h["links"].attrs.items():
        if k.startswith("history_names_"):
            v = v.decode() if isinstance(v, bytes) else str(v)
            names[int(k.split("_")[-1])] = [n for n in v.split(",") if n]
    out = []
    for n in dict.fromkeys(n for m in sorted(names) for n in names[m]):
        sel = [(mat == m, names[m].index(n)) for m in names if n in names[m]]
        out.append((n, sel))
    return out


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
        ends, shift = h["links/nodes"][:], h["links/shift"][:]
        pts = h["links/facet_points"][:].astype(np.float32)
        frame_n = x[ends[:, 1]] + shift * h.attrs["cell"] - x[ends[:, 0]]
        normal = frame_n / np.linalg.norm(frame_n, axis=1)[:, None]
        static = [("normal", normal), ("periodic", (np.abs(shift).sum(axis=1) > 0).astype(np.uint8)),
                  ("image", shift.astype(np.int32)), ("area", h["links/area"][:]),
                  ("length", h["links/length"][:]), ("link_id", h["links/global_id"][:].astype(np.int64))]
        hist_cols = history_columns(h, len(ends))
        per = pts.shape[0] // len(ends) if len(ends) else 6
        pents, fents = [], []
        for s in steps:
            g = h[f"steps/{s:06d}"]
            u, hist = g["u"][:], g["history"][:]
            pname, fname = f"particles_{s:06d}.vtu", f"facets_{s:06d}.vtu"
            write_vtu(os.path.join(out, pname), x,
                      [("displacement", u[:, :3]), ("rotation", u[:, 3:]), ("radius", rad),
                       ("particle_index", pi.astype(np.int64))], [], 1, 1)
            cells = [("damage", g["damage"][:]), ("broken", g["broken"][:].astype(np.uint8)),
                     ("opening", g["opening"][:]), ("sliding", g["sliding"][:]), ("stress", g["stress"][:])]
            cells += static
            for n, sel in hist_cols:
                col = np.zeros(len(ends))
                for links, c in sel:
                    col[links] = hist[links, c]
                cells.append((n, col))
            write_vtu(os.path.join(out, fname), pts, [], cells, per, 7)
            pents.append((s, "vtk_h5/" + pname))
            fents.append((s, "vtk_h5/" + fname))
    base = os.path.dirname(out)
    pvd(os.path.join(base, "particles_h5.pvd"), pents)
    pvd(os.path.join(base, "facets_h5.pvd"), fents)
    print(f"wrote {len(steps)} step(s) to {out}")


if __name__ == "__main__":
    main()
