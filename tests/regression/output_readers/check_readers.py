"""The files a quasi-static run leaves for ParaView and for the eye, read back
with the readers their users have, against results.h5 (h5py):
  1. every vtk/particles_*.vtu and vtk/facets_*.vtu, read by VTK's own XML
     reader (python3-vtk9): the point and facet counts, the particles'
     displacement and rotation, the damage of the most damaged link (matched
     by link_id), the total area of the broken facets (by the file's own
     polygons, measured by VTK, and by its area array) — all as in
     results.h5 at that step; the .pvd collections list exactly those files;
  2. results.xmf: well-formed XDMF whose every DataItem (HDF5 datasets and
     hyperslabs of them) resolves in results.h5 to its declared dimensions,
     one time per step of the file, and whose attributes at a VTK step equal
     the VTK arrays of the same name (one naming for both). (Debian 12's
     XDMF readers cannot be used: python3-xdmf does not load, VTK 9.1 is
     built without its XDMF module; the resolution is done here by hand);
  3. crack.png: 1200 x 1000 pixels, with pixels of the opening colour scale
     beyond those of an early step's picture without broken facets.
usage: check_readers.py LINKFEM DATA_DIR OUT_DIR"""
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "qs_common"))
from qs_tools import check, run, write_deck  # noqa: E402

import vtk  # noqa: E402  (python3-vtk9)
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402

SCRIPTS = os.path.join(os.path.dirname(__file__), "..", "..", "..", "scripts")
exe, data, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)
qs = os.path.join(out, "qs")
deck = os.path.join(out, "tension.in")
write_deck(deck, f"""Analysis quasistatic stop_ratio 0.5 vtk_every 3 checkpoint_every 0
Packing file "{os.path.join(data, 'yade_N100_s1.txt')}"
Links ratio 1.05 material 1
Material 1 LinkDamagePlastic kn 1.0 ks 0.25 eps0 1e-4 epsf 5e-4 c0 1e-2
Load uniaxial direction 1 0 0 strain 2e-3 steps 20
Output dir "{qs}"
""")
log = run([exe, deck])
ok = True
h5 = h5py.File(os.path.join(qs, "results.h5"), "r")
last = int(h5.attrs["last_step"])
n_links, n_nodes = len(h5["links/global_id"]), len(h5["nodes/x"])
gid = h5["links/global_id"][:]


def read_vtu(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    arrays = {}
    for d in (g.GetPointData(), g.GetCellData()):
        for i in range(d.GetNumberOfArrays()):
            arrays[d.GetArrayName(i)] = vtk_to_numpy(d.GetArray(i))
    return g, arrays


# 1. The VTK files.
vtk_steps = sorted(int(f[7:13]) for f in os.listdir(os.path.join(qs, "vtk")) if f.startswith("facets_"))
ok &= check("VTK steps", vtk_steps and vtk_steps[-1] == last and len(vtk_steps) >= 3, f"{vtk_steps} (last {last})")
for kind in ("particles", "facets"):
    listed = [int(d.get("timestep")) for d in ET.parse(os.path.join(qs, f"{kind}.pvd")).getroot().iter("DataSet")]
    ok &= check(f"{kind}.pvd lists the files", listed == vtk_steps, str(listed))
vtk_facets = {}
for s in vtk_steps:
    g5 = h5[f"steps/{s:06d}"]
    gp, p = read_vtu(os.path.join(qs, "vtk", f"particles_{s:06d}.vtu"))
    u = g5["u"][:]
    du = max(np.abs(p["displacement"] - u[:, :3]).max(), np.abs(p["rotation"] - u[:, 3:]).max())
    ok &= check(f"step {s} particles", gp.GetNumberOfPoints() == n_nodes and du == 0,
                f"{gp.GetNumberOfPoints()} points ({n_nodes}), max |u_vtk - u_h5| = {du:.1e}")
    gf, f = read_vtu(os.path.join(qs, "vtk", f"facets_{s:06d}.vtu"))
    vtk_facets[s] = f
    damage, broken, area = g5["damage"][:], g5["broken"][:] == 1, h5["links/area"][:]
    row = {int(i): k for k, i in enumerate(f["link_id"])}
    order = np.array([row[int(i)] for i in gid])  # h5 row -> vtk cell
    chosen = int(np.argmax(damage))
    sizes = vtk.vtkCellSizeFilter()
    sizes.SetInputData(gf)
    sizes.Update()
    polygon_area = vtk_to_numpy(sizes.GetOutput().GetCellData().GetArray("Area"))
    a_h5 = float(area[broken].sum())
    a_vtk = float(f["area"][f["broken"] == 1].sum())
    a_poly = float(polygon_area[f["broken"] == 1].sum())
    ok &= check(f"step {s} facets", gf.GetNumberOfCells() == n_links and f["damage"][order[chosen]] == damage[chosen]
                and abs(a_vtk - a_h5) <= 1e-12 * max(a_h5, 1) and abs(a_poly - a_h5) <= 1e-5 * max(a_h5, 1),
                f"{gf.GetNumberOfCells()} facets ({n_links}), omega of link {gid[chosen]} = {damage[chosen]:.6f}, "
                f"broken area {a_h5:.6f} (vtk array {a_vtk:.6f}, vtk polygons {a_poly:.6f})")
ok &= check("the run separates", h5["steps"][f"{last:06d}"]["broken"][:].sum() > 0,
            f"{int(h5['steps'][f'{last:06d}']['broken'][:].sum())} broken links at step {last}")

# 2. The XDMF description.
root = ET.parse(os.path.join(qs, "results.xmf")).getroot()


def resolve(item):
    """The array a DataItem stands for, from results.h5 (HDF, XML, HyperSlab)."""
    dims = [int(d) for d in item.get("Dimensions").split()]
    if item.get("ItemType") == "HyperSlab":
        sel, src = list(item)
        start, stride, count = np.array(sel.text.split(), dtype=int).reshape(3, -1)
        a = resolve(src)[tuple(slice(b, b + s * c, s) for b, s, c in zip(start, stride, count))]
    elif item.get("Format") == "HDF":
        name, path = item.text.strip().split(":")
        assert name == "results.h5", name
        a = h5[path][:]
    else:
        a = np.array(item.text.split(), dtype=float)
    a = a.reshape(dims) if a.size == np.prod(dims) else None
    return a


times, bad = [], []
for step_grid in root.find("Domain").find("Grid"):
    t = int(float(step_grid.find("Time").get("Value")))
    times.append(t)
    for grid in step_grid.findall("Grid"):
        for node in grid.iter("DataItem"):
            if node.get("ItemType") == "HyperSlab" or node.get("Format") == "HDF":
                try:
                    if resolve(node) is None:
                        bad.append(f"step {t} {grid.get('Name')}: {node.text} has not the declared size")
                except (KeyError, AssertionError) as e:
                    bad.append(f"step {t} {grid.get('Name')}: {e}")
        if t in vtk_facets and grid.get("Name") == "facets":
            for a in grid.findall("Attribute"):
                mine = resolve(a.find("DataItem")).reshape(n_links, -1)
                theirs = vtk_facets[t].get(a.get("Name"))
                if theirs is None:
                    bad.append(f"step {t}: XDMF attribute {a.get('Name')} is not in the VTK file")
                    continue
                f = vtk_facets[t]
                row = {int(i): k for k, i in enumerate(f["link_id"])}
                theirs = theirs.reshape(n_links, -1)[[row[int(i)] for i in gid]]
                if not np.array_equal(mine.astype(float), theirs.astype(float)):
                    bad.append(f"step {t}: {a.get('Name')} differs between results.xmf and the VTK file")
steps_h5 = sorted(int(k) for k in h5["steps"])
ok &= check("XDMF times = the steps of results.h5", times == steps_h5, f"{len(times)} steps")
ok &= check("XDMF data items resolve, attributes = VTK arrays", not bad, "; ".join(bad[:3]) or "all of them")

# 3. The crack picture.
import matplotlib.image as mpimg  # noqa: E402
from matplotlib import colormaps  # noqa: E402

png = os.path.join(qs, "crack.png")
ok &= check("crack.png written", os.path.exists(png) and "crack picture:" in log, png)
subprocess.run([sys.executable, os.path.join(SCRIPTS, "plot_crack.py"), os.path.join(qs, "results.h5"), "--step", "1",
                "--out", os.path.join(out, "step1.png")], check=True)
cmap = colormaps["plasma"](np.linspace(0, 1, 256))[:, :3]


def scale_pixels(path):
    img = mpimg.imread(path)[:, :, :3]
    flat = img.reshape(-1, 3)
    coloured = flat[(flat.max(axis=1) - flat.min(axis=1)) > 0.25]  # not white, black or grey
    d = np.min(((coloured[:, None, :] - cmap[None, ::8, :]) ** 2).sum(axis=2), axis=1)
    return img.shape, int(np.count_nonzero(d < 0.01))


shape, n_end = scale_pixels(png)
_, n_start = scale_pixels(os.path.join(out, "step1.png"))
ok &= check("crack.png size", shape[:2] == (1000, 1200), f"{shape[1]} x {shape[0]}")
ok &= check("crack.png shows the broken facets", n_end > n_start + 2000,
            f"{n_end} pixels of the opening scale, {n_start} at step 1 (no broken facets: the colour bar)")
sys.exit(0 if ok else 1)
