#!/usr/bin/python3
"""The crack of a quasi-static run as a picture: the broken facets of step K
(default: the last) of OUTDIR/results.h5, filled and coloured by their
opening (the normal jump L ε_N at the facet), seen along the three cell axes
and along the normal of the main crack plane (scripts/crack_planes.py; where
it finds none, the mean normal of the broken facets), with the cell outline.
Facets are folded into the cell (each by the period that brings its centre
inside), so a crack crossing the boundary reads as one surface.
usage: plot_crack.py OUTDIR/results.h5 [--step K] [--out PNG] [--omega W] [--dpi D] [--colours N]
--out: default OUTDIR/crack.png (step K > 0 given: crack_NNNNNN.png).
--dpi: pixels per inch of the 12 x 10 inch picture (default 100: 1200 x 1000).
--colours: a palette PNG of N colours (a third of the size, for documents).
Facets count as broken where the file's per-step `broken` flag is set (or,
with --omega, where the damage exceeds W)."""
import argparse
import itertools
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import crack_planes  # noqa: E402

WIDTH, HEIGHT, DPI = 12.0, 10.0, 100  # the picture is 1200 x 1000 pixels
CMAP = "plasma"


def read_step(path, step=None, omega=None):
    """Folded polygons of the broken facets (k x 6 x 3), their opening, the
    cell, the step, and (a, b, damage) of all links for the plane search."""
    with h5py.File(path, "r") as f:
        cell = np.array(f.attrs["cell"], dtype=float)
        last = int(f.attrs["last_step"])
        step = last if step is None else step
        if step < 1 or step > last or f"steps/{step:06d}" not in f:
            raise KeyError(f"no step {step} in {path} (steps 1 … {last})")
        g = f[f"steps/{step:06d}"]
        poly = f["links/facet_points"][:].reshape(-1, 6, 3) if "facet_points" in f["links"] else None
        damage, opening = g["damage"][:], g["opening"][:]
        broken = damage > omega if omega is not None else g["broken"][:] == 1
        info = {k: float(f[f"macro/{k}"][step - 1, 0]) for k in ("E_load", "S_load")}
        info["peak"] = float(np.abs(f["macro/S_load"][:last, 0]).max())
    if poly is None:
        raise KeyError("the file has no /links/facet_points (written by an older linkfem)")
    a, b, dmg, _, _ = crack_planes.read_links_h5(path, step)
    poly = poly[broken]
    centre = poly.mean(axis=1)
    poly = poly - (np.floor(centre / cell) * cell)[:, None, :]  # fold: centres into [0, C)
    return poly, opening[broken], cell, step, (a, b, dmg), info


def view_basis(d):
    """Orthonormal (e1, e2) of the picture plane for a view along d, e1 x e2 = d."""
    d = d / np.linalg.norm(d)
    helper = np.array([0.0, 0.0, 1.0]) if abs(d[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(helper, d)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(d, e1), d


def crack_normal(links, cell, poly):
    """The normal of the main crack plane (crack_planes.py), or the dominant
    normal of the broken facets; and a label."""
    a, b, dmg = links
    if np.count_nonzero(dmg > 0.9) > 5000:  # the plane search is quadratic: the densest family instead
        fam = np.array(crack_planes.damage_bands(a, b, dmg, cell)[0][1], dtype=float)
        n = fam / cell
        return n / np.linalg.norm(n), "normal of lattice planes ({:g} {:g} {:g})".format(*fam)
    planes = crack_planes.find_crack_planes(a, b, dmg, cell)
    if planes:
        fam = np.array(planes[0]["family"], dtype=float)
        n = fam / cell
        return n / np.linalg.norm(n), "normal of crack plane ({} {} {})".format(*planes[0]["family"])
    if len(poly):
        nrm = np.cross(poly[:, 1] - poly[:, 0], poly[:, 2] - poly[:, 0])
        nrm /= np.linalg.norm(nrm, axis=1)[:, None]
        w, v = np.linalg.eigh(nrm.T @ nrm)
        return v[:, -1], "mean normal of the broken facets"
    return np.array([1.0, 1.0, 1.0]) / np.sqrt(3.0), "diagonal (no broken facets)"


def direction(e):
    """x, y, z, or the components of a picture axis."""
    for i, name in enumerate("xyz"):
        if abs(abs(e[i]) - 1) < 1e-9:
            return ("−" if e[i] < 0 else "") + name
    return "({:.2f}, {:.2f}, {:.2f})".format(*e)


def draw(ax, poly, opening, cell, d, title, norm, cmap):
    from matplotlib.collections import LineCollection, PolyCollection
    e1, e2, e3 = view_basis(np.asarray(d, dtype=float))
    corners = np.array(list(itertools.product(*[(0.0, c) for c in cell])))
    edges = [(i, j) for i, j in itertools.combinations(range(8), 2)
             if np.count_nonzero(corners[i] != corners[j]) == 1]
    p2 = lambda x: np.stack([x @ e1, x @ e2], axis=-1)  # noqa: E731
    if len(poly):
        order = np.argsort(poly.mean(axis=1) @ e3)  # far ones first (painter's order)
        pc = PolyCollection(p2(poly[order]), array=opening[order], cmap=cmap, norm=norm, edgecolors="none")
        ax.add_collection(pc)
    ax.add_collection(LineCollection(p2(corners)[np.array(edges)], colors="black", linewidths=1.0))
    c2 = p2(corners)
    pad = 0.03 * np.ptp(c2, axis=0).max()
    ax.set_xlim(c2[:, 0].min() - pad, c2[:, 0].max() + pad)
    ax.set_ylim(c2[:, 1].min() - pad, c2[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_xlabel("→ " + direction(e1), fontsize=9)
    ax.set_ylabel("→ " + direction(e2), fontsize=9)
    ax.set_title(title, fontsize=10)


def plot(path, step=None, out=None, omega=None, dpi=DPI, colours=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import Normalize

    asked = step
    poly, opening, cell, step, links, info = read_step(path, step, omega)
    n, label = crack_normal(links, cell, poly)
    top = float(opening.max()) if len(opening) and opening.max() > 0 else 1.0
    norm, cmap = Normalize(0.0, top), plt.get_cmap(CMAP)
    fig, axes = plt.subplots(2, 2, figsize=(WIDTH, HEIGHT), dpi=dpi)
    views = [((1, 0, 0), "along x"), ((0, 1, 0), "along y"), ((0, 0, 1), "along z"), (n, "along the " + label)]
    for ax, (d, t) in zip(axes.flat, views):
        draw(ax, poly, opening, cell, d, t, norm, cmap)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.subplots_adjust(left=0.03, right=0.86, bottom=0.03, top=0.9, wspace=0.08, hspace=0.12)
    cax = fig.add_axes([0.89, 0.15, 0.025, 0.65])
    fig.colorbar(sm, cax=cax, label="opening L·ε_N of the broken facets")
    ratio = info["S_load"] / info["peak"] if info["peak"] else 0.0
    where = os.path.join(os.path.basename(os.path.dirname(os.path.abspath(path))), os.path.basename(path))
    fig.suptitle(f"{where}\nstep {step}: E_load = {info['E_load']:.4g}, S_load = {ratio:.3f} × peak; "
                 f"{len(poly)} broken facets (folded into the cell)", fontsize=11)
    if out is None:
        base = os.path.dirname(os.path.abspath(path))
        out = os.path.join(base, "crack.png" if asked is None else f"crack_{step:06d}.png")
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    if colours:
        from PIL import Image  # python3-pil, matplotlib's own image library
        with Image.open(out) as im:
            im.convert("RGB").quantize(colors=colours, method=Image.Quantize.MEDIANCUT).save(out, optimize=True)
    return out, len(poly)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", help="results.h5 of a quasi-static run")
    ap.add_argument("--step", type=int, help="step (default: the last)")
    ap.add_argument("--out", help="PNG to write (default: beside the results file)")
    ap.add_argument("--omega", type=float, help="damage above which a facet counts as broken (default: the material's flag)")
    ap.add_argument("--dpi", type=float, default=DPI, help=f"pixels per inch (default {DPI}: 1200 x 1000 pixels)")
    ap.add_argument("--colours", type=int, help="write a palette PNG of this many colours (smaller)")
    o = ap.parse_args(argv)
    try:
        out, k = plot(o.results, o.step, o.out, o.omega, o.dpi, o.colours)
    except (OSError, KeyError) as e:
        sys.exit(f"plot_crack.py: {o.results}: {e}")
    print(f"{out}: {k} broken facets")
    return 0


if __name__ == "__main__":
    sys.exit(main())
