#!/usr/bin/python3
"""The example plug-in the way a user gets it: install LinkFEM into a fresh
prefix, build examples/plugins/mohr_coulomb as a separate CMake project
against that prefix, and run decks that load it with `Plugin`.

Checks (each can fail):
 1. the installed `linkfem --list --plugin` lists MohrCoulombDamage with its path;
 2. the plug-in links to liblinkfem.so (a DT_NEEDED entry) rather than copying it;
 3. cell level, `Analysis quasistatic`: a periodic cell compressed isotropically
    (all strains driven), then sheared (E_xy driven):
    a. with mu = 0 the plug-in gives the same steps.csv as the compiled-in
       LinkDamagePlastic with tanphi = 0 (the same law, docs/model.md §5);
    b. friction (mu 0.4) adds shear strength, and adds more under more confinement;
    c. quantitatively, on a simple cubic cell where every link's state is known in
       closed form: the plateau shear stress is g (c0 + mu k_N e), g = A/L^2, so
       d tau / d |S_xx| = mu exactly (see the comment at 3c);
 4. the walk-through of docs/writing-a-material.md is examples/plugins/brittle_link,
    builds as written, and its deck (BrittleLink, a damage law whose history
    names no built-in uses, uniaxial tension of the N = 100 cell) runs to
    separation: damaged-link count growing, dissipation control after the peak,
    exit 0 below 2 % of the peak; its elastic slope equals the homogenized E_z
    and w_links the sum of the law's dissipation over the links (see 4 below).
usage: run_example.py BUILD_DIR SOURCE_DIR WORK_DIR CMAKE
"""
import csv
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

build_dir, source_dir, work, cmake = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
prefix = os.path.join(work, "prefix")
plugin_build = os.path.join(work, "build")
failures = []


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        print("FAILED:", " ".join(cmd), "\n", r.stdout[-4000:], r.stderr[-4000:])
        sys.exit(1)
    return r.stdout


run([cmake, "--install", build_dir, "--prefix", prefix])
run([cmake, "-S", os.path.join(source_dir, "examples/plugins/mohr_coulomb"), "-B", plugin_build,
     "-DCMAKE_PREFIX_PATH=" + prefix, "-DCMAKE_BUILD_TYPE=Release"])
run([cmake, "--build", plugin_build])
lib = os.path.join(plugin_build, "libmohr_coulomb.so")
exe = os.path.join(prefix, "bin", "linkfem")

listing = run([exe, "--list", "--plugin", lib])
if "MohrCoulombDamage  [" + os.path.realpath(lib) + "]" not in listing:
    failures.append("--list does not show MohrCoulombDamage with its origin:\n" + listing)
with open(lib, "rb") as f:
    data = f.read()
if b"liblinkfem.so" not in data or len(data) > 2_000_000:
    failures.append("the plug-in does not look like it links liblinkfem.so (size %d)" % len(data))

packing = os.path.join(source_dir, "tests/data/yade_N100_s1.txt")

def number(text):
    try:
        return float(text)
    except ValueError:  # a word column (e.g. the control mode)
        return text


# 4. The walk-through of docs/writing-a-material.md: its cmake and cpp blocks
#    are examples/plugins/brittle_link (compared here, so neither drifts from
#    the other), built out of tree as the page says, and its deck run: uniaxial
#    tension of the N = 100 cell to separation under integration implicit.
#    BrittleLink's history is "kappa_eq", a name no built-in material uses, so
#    what is checked comes through LinkMaterial's damage()/broken()/
#    dissipation() queries, never through history names.
sys.path.insert(0, os.path.join(source_dir, "tests/regression/qs_common"))
from qs_tools import homogenized_D, links_damage_dissipation  # noqa: E402

doc = open(os.path.join(source_dir, "docs/writing-a-material.md")).read()
blocks = {}
for part in doc.split("```")[1::2]:
    lang, _, body = part.partition("\n")
    blocks.setdefault({"": "deck", "text": "deck"}.get(lang.strip(), lang.strip()), body)
example = os.path.join(source_dir, "examples/plugins/brittle_link")
for lang, name in (("cmake", "CMakeLists.txt"), ("cpp", "brittle_link.cpp")):
    if blocks.get(lang) != open(os.path.join(example, name)).read():
        failures.append("the guide's %s block is not examples/plugins/brittle_link/%s" % (lang, name))
brittle = os.path.join(work, "brittle_link")
shutil.copytree(example, brittle)
with open(os.path.join(brittle, "tension.in"), "w") as f:
    f.write(blocks["deck"].replace("/path/to/linkfem/tests/data/yade_N100_s1.txt", packing))
run([cmake, "-S", brittle, "-B", os.path.join(brittle, "build"), "-DCMAKE_PREFIX_PATH=" + prefix,
     "-DCMAKE_BUILD_TYPE=Release"])
run([cmake, "--build", os.path.join(brittle, "build")])
brittle_lib = os.path.realpath(os.path.join(brittle, "build/libbrittle_link.so"))
if "BrittleLink  [" + brittle_lib + "]" not in run([exe, "--list", "--plugin", brittle_lib]):
    failures.append("the walk-through's BrittleLink is not listed with its path")
stdout = run([exe, "tension.in", "-o", os.path.join(brittle, "run/qs")], cwd=brittle)
with open(os.path.join(brittle, "run/qs/steps.csv")) as f:
    rows = [{k: number(v) for k, v in r.items()} for r in csv.DictReader(f)]
S = [r["S_load"] for r in rows]
peak_i = max(range(len(S)), key=lambda i: S[i])
n_dam = [r["n_damaged"] for r in rows]
n_brk = [r["n_broken"] for r in rows]
controls = [r["control"] for r in rows]
print("4: %d steps; peak S_zz %.6e at step %d; end S_zz %.3e (%.4f x peak); n_damaged %d -> %d, "
      "n_broken %d; %d steps under dissipation control"
      % (len(rows), S[peak_i], peak_i + 1, S[-1], S[-1] / S[peak_i], n_dam[0], n_dam[-1], n_brk[-1],
         controls.count("dissipation")))
# (a) the damaged-link count, through damage(): none in the elastic first step,
#     then growing (never falling: damage does not heal) to most of the links
#     around the crack; broken() counts links that are gone.
if not (n_dam[0] == 0 and n_dam[-1] > 10 and all(b >= a for a, b in zip(n_dam, n_dam[1:])) and n_brk[-1] > 0):
    failures.append("damaged/broken link counts wrong: n_damaged %s, n_broken at the end %d" % (n_dam, n_brk[-1]))
#     At the last step, against BrittleLink's omega(kappa_eq) computed here from
#     each link's history in results.h5: the damage written per link, and the
#     two counts (omega > 0; omega > 0.99, LinkMaterial's default broken()).
with h5py.File(os.path.join(brittle, "run/qs/results.h5"), "r") as f:
    last = f["steps/%06d" % int(f.attrs["last_step"])]
    kappa, damage, broken = last["history"][:, 0], last["damage"][:], last["broken"][:]
omega = np.where(kappa > 1e-4, 1 - 1e-4 / np.maximum(kappa, 1e-4) * np.exp(-(kappa - 1e-4) / 1e-3), 0.0)
print("4a: last step: %d links with omega > 0, %d with omega > 0.99 (from kappa_eq); max |damage - omega| %.1e"
      % (np.count_nonzero(omega > 0), np.count_nonzero(omega > 0.99), np.max(np.abs(damage - omega))))
if not (np.max(np.abs(damage - omega)) <= 1e-12 and np.count_nonzero(omega > 0) == n_dam[-1]
        and np.count_nonzero(omega > 0.99) == n_brk[-1] == np.count_nonzero(broken)):
    failures.append("per-link damage or the counts disagree with omega(kappa_eq) of the history")
# (b) past the peak the analysis follows the softening under dissipation
#     control, which it enters only when it sees damaged links.
if "dissipation" not in controls[peak_i:]:
    failures.append("dissipation control was never entered after the peak (control column: %s)" % controls)
# (c) the cell separated: exit 0 (run() checks it), the stress after the peak
#     below stop_ratio = 2 % of it (a stop that needs damaged links too).
if not (peak_i < len(rows) - 1 and S[-1] < 0.02 * S[peak_i] and "fell below 0.020000 x its peak" in stdout):
    failures.append("the run did not end separated: end S_zz %.3e, peak %.3e" % (S[-1], S[peak_i]))
# (d) numbers against independent values. The elastic first step: its slope is
#     the cell's Young's modulus along z, E_z = 1/C_33 of the homogenization of
#     the same packing with LinkElastic of the same k_N, k_S (a linear solve).
D = homogenized_D(exe, packing, 1.0, 0.25, os.path.join(work, "brittle_homog"))
E_z = 1.0 / np.linalg.inv(D)[2, 2]
slope = S[0] / rows[0]["E_load"]
print("4d: elastic slope S_zz/E_zz = %.10e, homogenized E_z = %.10e (rel. diff %.1e)"
      % (slope, E_z, abs(slope - E_z) / E_z))
if not abs(slope - E_z) <= 1e-6 * E_z:
    failures.append("elastic slope %.10e differs from the homogenized E_z %.10e" % (slope, E_z))
# ... and w_links, the links' dissipation the analysis summed, against the sum
#     over links of A L D(kappa_eq) / V with D = the integral of 1/2 k_N k^2 d omega
#     for BrittleLink's omega, integrated numerically here, of each link's
#     final kappa_eq in results.h5.
closed = links_damage_dissipation(os.path.join(brittle, "run"), packing, 1.0, 1e-4, 1e-3, history="kappa_eq")
w_links, dissipated = rows[-1]["w_links"], rows[-1]["dissipated"]
print("4d: w_links = %.9e, sum A L D(kappa_eq)/V = %.9e (rel. diff %.1e); w_ext - w_stored = %.6e"
      % (w_links, closed, abs(w_links - closed) / closed, dissipated))
if not abs(w_links - closed) <= 1e-6 * closed:
    failures.append("w_links %.9e differs from the links' closed-form dissipation %.9e" % (w_links, closed))


def cell(name, material, confinement, plugin=True):
    """Run the confined shear deck; return the rows of steps.csv as dicts of floats."""
    e = -confinement
    deck = os.path.join(work, name + ".in")
    with open(deck, "w") as f:
        f.write("# isotropic compression to %g, then shear E_xy at fixed normal strains\n" % e)
        if plugin:  # by file name, found through LINKFEM_PLUGIN_PATH
            f.write('Plugin "libmohr_coulomb.so"\n')
        # only steps.csv is read: no VTK, checkpoint or crack picture (matplotlib, seconds)
        f.write("Analysis quasistatic integration implicit vtk_every -1 checkpoint_every 0 crack_picture 0\n")
        f.write('Packing file "%s"\n' % packing)
        f.write("Links ratio 1.05 material 1\n")
        f.write("Material 1 %s\n" % material)
        f.write("Load strain strain %g %g %g 0 0 0 steps 2\n" % (e, e, e))
        f.write("Load strain strain %g %g %g 0 0 1.5e-3 steps 15\n" % (e, e, e))
    env = dict(os.environ, LINKFEM_PLUGIN_PATH=plugin_build)
    out = os.path.join(work, "out_" + name)
    run([exe, deck, "-o", out], env=env)
    with open(os.path.join(out, "steps.csv")) as f:
        return [{k: number(v) for k, v in row.items()} for row in csv.DictReader(f)]


common = "kn 1.0 ks 0.25 eps0 1e-4 epsf 5e-4 c0 2e-4"
# 3a. The same law compiled in and loaded as a plug-in.
P1, P2 = 1e-4, 3e-4  # isotropic confining strains
a = cell("mc_mu0_p%g" % P1, "MohrCoulombDamage %s mu 0" % common, P1)
b = cell("ldp_tanphi0", "LinkDamagePlastic %s tanphi 0" % common, P1, plugin=False)
if len(a) != len(b):
    failures.append("plug-in and compiled-in runs took %d and %d steps" % (len(a), len(b)))
else:
    scale = max(abs(r["S_xy"]) for r in b)
    stresses = ("S_xx", "S_yy", "S_zz", "S_yz", "S_zx", "S_xy")
    diff = max(abs(ra[k] - rb[k]) for ra, rb in zip(a, b) for k in stresses)
    # Same arithmetic in the same order: equal to the printed digits (12).
    if not diff <= 1e-10 * scale:
        failures.append("plug-in (mu 0) and LinkDamagePlastic (tanphi 0) differ by %.3e (scale %.3e)" % (diff, scale))
    print("3a: max |S plug-in - S compiled-in| = %.3e (scale %.3e)" % (diff, scale))


def peak(rows):
    """Peak shear stress and the mean pressure at that step."""
    r = max(rows, key=lambda r: abs(r["S_xy"]))
    return abs(r["S_xy"]), -(r["S_xx"] + r["S_yy"] + r["S_zz"]) / 3


# 3b. Shear stress at the end of the shear segment against confinement, with
#     and without friction. Without friction confinement already matters (less
#     tension, less damage), so the friction effect is the difference of the
#     two: it must be positive and grow with the pressure, as mu * pressure does
#     in each link's cap. (How much of the link-level mu p reaches the cell
#     depends on how many links are at their cap; not checked here.)
def final(rows):
    r = rows[-1]
    return abs(r["S_xy"]), -(r["S_xx"] + r["S_yy"] + r["S_zz"]) / 3


tau = {(0.0, P1): final(a)}
for mu, p in ((0.0, P2), (0.4, P1), (0.4, P2)):
    tau[(mu, p)] = final(cell("mc_mu%g_p%g" % (mu, p), "MohrCoulombDamage %s mu %g" % (common, mu), p))
gain = {p: tau[(0.4, p)][0] - tau[(0.0, p)][0] for p in (P1, P2)}
print("3b: (S_xy, mean pressure):", {k: "(%.5e, %.5e)" % v for k, v in tau.items()})
print("3b: friction gain of S_xy at confinement %g: %.4e, at %g: %.4e" % (P1, gain[P1], P2, gain[P2]))
if not 0 < gain[P1] < gain[P2]:
    failures.append("the friction gain of shear strength does not grow with confinement: %s" % gain)
if not tau[(0.4, P2)][1] > tau[(0.4, P1)][1] > 0:
    failures.append("the mean pressure does not follow the confining strain")


# 3c. Quantitative: a 5 x 5 x 5 simple cubic cell (spacing L = 2R, links to the
#     6 nearest neighbours only at I_R = 1.05; 5^3 has no zero-energy mode).
#     Driven strains E_xx = E_yy = -e, E_zz = 0, then engineering shear
#     gamma_xy. By the lattice's symmetry the particles do not rotate and the
#     strain is affine, so every x- and y-link has eps_N = -e, sigma_N = -k_N e
#     (no damage in compression) and, once yielded, shear stress
#     c = c0 + mu k_N e; z-links carry nothing. Love-Weber per particle
#     (volume L^3, one x- and one y-link of area A and length L) gives
#     S_xx = -g k_N e and S_xy = g c with g = A / L^2, hence
#         S_xy(plateau) = g c0 + mu |S_xx|:
#     the slope of the plateau against |S_xx| is mu, and its intercept g c0
#     equals what mu = 0 gives. Neither number depends on how A is chosen.
n_sc, L_sc = 5, 2.0
cubic = os.path.join(work, "simple_cubic_5.txt")
with open(cubic, "w") as f:
    f.write("# cell %g %g %g\n" % ((n_sc * L_sc,) * 3))
    for i in range(n_sc):
        for j in range(n_sc):
            for k in range(n_sc):
                f.write("%g %g %g 1\n" % ((i + 0.5) * L_sc, (j + 0.5) * L_sc, (k + 0.5) * L_sc))


def cubic_plateau(name, mu, e):
    deck = os.path.join(work, name + ".in")
    with open(deck, "w") as f:
        f.write('Plugin "libmohr_coulomb.so"\n')
        f.write("Analysis quasistatic integration implicit vtk_every -1 checkpoint_every 0 crack_picture 0\n")
        f.write('Packing file "%s"\n' % cubic)
        f.write("Links ratio 1.05 material 1\n")
        f.write("Material 1 MohrCoulombDamage %s mu %g\n" % (common, mu))
        f.write("Load strain strain %g %g 0 0 0 0 steps 2\n" % (-e, -e))
        # yield at gamma = 2 c / k_S <= 2.6e-3 here; 6e-3 is well on the plateau
        f.write("Load strain strain %g %g 0 0 0 6e-3 steps 12\n" % (-e, -e))
    out = os.path.join(work, "out_" + name)
    run([exe, deck, "-o", out], env=dict(os.environ, LINKFEM_PLUGIN_PATH=plugin_build))
    with open(os.path.join(out, "steps.csv")) as f:
        last = list(csv.DictReader(f))[-1]
    return abs(float(last["S_xy"])), abs(float(last["S_xx"]))


mu_sc = 0.4
(t1, p1), (t2, p2) = (cubic_plateau("sc_p%g" % e, mu_sc, e) for e in (1e-4, 3e-4))
t0, _ = cubic_plateau("sc_mu0", 0.0, 1e-4)
slope = (t2 - t1) / (p2 - p1)
g = p1 / (1.0 * 1e-4)  # |S_xx| = g k_N e with k_N = 1
print("3c: simple cubic plateau S_xy = %.6e, %.6e at |S_xx| = %.6e, %.6e: slope %.9f (mu %g)"
      % (t1, t2, p1, p2, slope, mu_sc))
print("3c: intercept %.6e, mu = 0 plateau %.6e, g c0 = %.6e" % (t1 - mu_sc * p1, t0, g * 2e-4))
if not abs(slope - mu_sc) <= 1e-6 * mu_sc:
    failures.append("cell-level friction slope %.9f differs from mu = %g" % (slope, mu_sc))
for label, value in (("intercept", t1 - mu_sc * p1), ("mu = 0 plateau", t0)):
    if not abs(value - g * 2e-4) <= 1e-6 * g * 2e-4:
        failures.append("%s %.6e differs from g c0 = %.6e" % (label, value, g * 2e-4))

for f in failures:
    print("FAIL:", f)
print("ok" if not failures else "%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
