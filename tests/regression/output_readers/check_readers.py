"""The files a quasi-static run leaves for ParaView and for the eye, read back
with the readers their users have, against results.h5 (h5py):
  1. every vtk/particles_*.vtu and vtk/facets_*.vtu, read by VTK's own XML
     reader (python3-vtk9): the point and facet counts, the particles'
     displacement and rotation, the damage of the most damaged link (matched
     by link_id), the total area of the broken facets (by the file's own
     polygons, measured by VTK, and by its area array) — all as in
     results.h5 at that step; the .pvd collections list exactly those files;
  2. results.xmf, read by libXdmf3, the XDMF library behind ParaView's
     Xdmf3 reader (xdmf_library.py: Debian 12's VTK 9.1 is built without
     its XDMF module and python3-xdmf does not load): one time per step of
     results.h5, every array (HDF5 datasets, hyperslabs of them) of the
     declared size, and at every step the facet count, the damage of the most
     damaged link, the total area of the broken facets (by the XDMF polygons)
     and the particles' u as in results.h5; at a VTK step its attributes
     equal the VTK arrays of the same name (one naming for both);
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
import xdmf_library  # noqa: E402  (libXdmf3)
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

# 2. results.xmf read by libXdmf3 (the library of ParaView's Xdmf3 reader):
# one time per step of results.h5; at every step the declared sizes of all
# its arrays (HDF5 datasets and hyperslabs) hold, the facet count, the damage
# of the chosen link and the total area of the broken facets (by the XDMF
# polygons themselves) are those of results.h5, and the particles' u; at a
# VTK step every attribute equals the VTK array of the same name.
series = xdmf_library.TimeSeries(os.path.join(qs, "results.xmf"))
steps_h5 = sorted(int(k) for k in h5["steps"])
times = [int(t) for t, _ in series.steps]
ok &= check("XDMF times = the steps of results.h5", times == steps_h5, f"{len(times)} steps, {times[0]} … {times[-1]}")
area = h5["links/area"][:]
bad, shown = [], []
for time_value, grids in series.steps:
    t = int(time_value)
    g5 = h5[f"steps/{t:06d}"]
    p, fc = grids.get("particles"), grids.get("facets")
    if p is None or fc is None:
        bad.append(f"step {t}: grids {sorted(grids)}")
        continue
    arrays = {}
    for grid, n in ((p, n_nodes), (fc, n_links)):
        for name in grid.attribute_names():
            try:
                arrays[grid.name, name] = grid.attribute(name)
            except RuntimeError as e:
                bad.append(f"step {t}: {e}")
    u = g5["u"][:]
    du = max(np.abs(arrays["particles", "displacement"] - u[:, :3]).max(),
             np.abs(arrays["particles", "rotation"] - u[:, 3:]).max())
    pts, poly = fc.points(), fc.connectivity()
    v = pts[poly]  # facets x corners x 3: the polygon areas by the XDMF topology and geometry
    polygon_area = 0.5 * np.linalg.norm(np.cross(v, np.roll(v, -1, axis=1)).sum(axis=1), axis=1)
    broken, damage = g5["broken"][:] == 1, g5["damage"][:]
    chosen = int(np.argmax(damage))
    a_h5, a_xdmf = float(area[broken].sum()), float(polygon_area[arrays["facets", "broken"] == 1].sum())
    if (p.n_elements, fc.n_elements) != (n_nodes, n_links) or du != 0 \
            or arrays["facets", "damage"][chosen] != damage[chosen] or abs(a_xdmf - a_h5) > 1e-5 * max(a_h5, 1):
        bad.append(f"step {t}: {p.n_elements} particles, {fc.n_elements} facets, max |du| {du:.1e}, omega of link "
                   f"{gid[chosen]} {arrays['facets', 'damage'][chosen]} ({damage[chosen]}), broken area {a_xdmf} ({a_h5})")
    if t == last:
        shown = [f"{fc.n_elements} facets", f"omega of link {gid[chosen]} = {damage[chosen]:.6f}",
                 f"broken area {a_xdmf:.6f} (results.h5: {a_h5:.6f})"]
    if t in vtk_facets:
        f = vtk_facets[t]
        row = {int(i): k for k, i in enumerate(f["link_id"])}
        order = [row[int(i)] for i in gid]
        for (grid, name), a in arrays.items():
            if grid != "facets":
                continue
            theirs = f.get(name)
            if theirs is None:
                bad.append(f"step {t}: XDMF attribute {name} is not in the VTK file")
            elif not np.array_equal(a.reshape(n_links, -1), theirs.reshape(n_links, -1)[order].astype(float)):
                bad.append(f"step {t}: {name} differs between results.xmf and the VTK file")
ok &= check("libXdmf3 reads every step as results.h5 holds it, attributes = VTK arrays", not bad,
            "; ".join(bad[:3]) or f"last step: {', '.join(shown)}")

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
