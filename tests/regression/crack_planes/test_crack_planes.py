#!/usr/bin/python3
"""scripts/crack_planes.py on damage patterns whose number of crack planes is
known by construction: the links of the N = 100 test packing (the link search
of the decks, |x_j - x_i| <= 2 * 1.05 * R with the nearest periodic image)
with omega = 1 on exactly the links that chosen lattice planes cut, plus
scattered damage that forms no plane."""
import os
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(HERE)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import crack_planes as cp  # noqa: E402

PACKING = os.path.join(ROOT, "tests", "data", "yade_N100_s1.txt")


def packing_links(path, ratio=1.05):
    cell = cp.cell_of_packing(path)
    p = np.loadtxt(path, comments="#")
    x, r = p[:, :3], p[:, 3]
    a, b = [], []
    for i in range(len(x)):
        for j in range(i + 1, len(x)):
            d = x[j] - x[i]
            d -= cell * np.round(d / cell)  # nearest image
            if np.linalg.norm(d) <= ratio * (r[i] + r[j]):
                a.append(x[i]), b.append(d)
    return np.array(a), np.array(b), cell


A, B, CELL = packing_links(PACKING)


def cut_by(family, position):
    """The links the plane of `family` at `position` (distance along its normal) cuts."""
    g = np.array(family) / CELL
    d = 1 / np.linalg.norm(g)
    return cp._cut_by_plane(A @ g, B @ g, position / d)


def scattered(fraction, seed):
    rng = np.random.default_rng(seed)
    return rng.random(len(A)) < fraction


class CrackPlanes(unittest.TestCase):
    def count(self, broken):
        omega = np.where(broken, 1.0, 0.3)
        return cp.find_crack_planes(A, B, omega, CELL)

    def test_links_and_cell(self):
        # The deck's link search finds 1563 links for N = 400; about 4 per particle here too.
        self.assertGreater(len(A), 300)
        self.assertLess(len(A), 500)

    def test_no_damage_no_plane(self):
        self.assertEqual(len(self.count(np.zeros(len(A), bool))), 0)

    def test_scattered_damage_no_plane(self):
        # 15 % of the links broken at random: about as many as one plane cuts, no plane.
        self.assertEqual(len(self.count(scattered(0.15, 1))), 0)

    def test_widespread_damage_no_plane(self):
        # 30 % broken at random: some plane cuts more than half broken links
        # (0.52 for this seed), but no more than twice the cell's 30 %.
        self.assertEqual(len(self.count(scattered(0.3, 1))), 0)

    def test_one_face_plane(self):
        broken = cut_by((1, 0, 0), 3.1)
        planes = self.count(broken)
        self.assertEqual(len(planes), 1)
        self.assertEqual(planes[0]["family"], (1, 0, 0))
        self.assertEqual(planes[0]["links"], int(broken.sum()))
        self.assertAlmostEqual(planes[0]["coverage"], 1.0)

    def test_one_plane_with_scattered_damage(self):
        planes = self.count(cut_by((0, 1, 0), 5.0) | scattered(0.08, 2))
        self.assertEqual(len(planes), 1)
        self.assertEqual(planes[0]["family"], (0, 1, 0))

    def test_two_parallel_planes(self):
        planes = self.count(cut_by((0, 0, 1), 1.0) | cut_by((0, 0, 1), 5.5))
        self.assertEqual(len(planes), 2)
        self.assertEqual({p["family"] for p in planes}, {(0, 0, 1)})
        self.assertEqual(sorted(round(p["position"]) for p in planes), [1, 5])  # near 1.0 and 5.5

    def test_two_crossing_planes(self):
        planes = self.count(cut_by((1, 0, 0), 2.0) | cut_by((0, 1, 0), 6.0))
        self.assertEqual(len(planes), 2)
        self.assertEqual({p["family"] for p in planes}, {(1, 0, 0), (0, 1, 0)})

    def test_diagonal_plane(self):
        planes = self.count(cut_by((1, -1, 0), 2.5))
        self.assertEqual(len(planes), 1)
        self.assertEqual(planes[0]["family"], (1, -1, 0))

    def test_half_a_plane_is_no_plane(self):
        # A crack across 40 % of the face plane: a partial crack, not a crack plane.
        broken = cut_by((1, 0, 0), 3.1) & ((A[:, 1] + 0.5 * B[:, 1]) % CELL[1] < 0.4 * CELL[1])
        self.assertEqual(len(self.count(broken)), 0)


class DamageBands(unittest.TestCase):
    """--bands: the concentration of damaged midpoints per lattice family."""

    def bands(self, broken):
        return cp.damage_bands(A, B, np.where(broken, 1.0, 0.3), CELL)

    def test_inclined_plane_beyond_the_unit_indices(self):
        # A (2 0 -1) plane is none of the 13 families of the plane search.
        broken = cut_by((2, 0, -1), 0.3)
        (r0, f0), (r1, _) = self.bands(broken)[:2]
        self.assertEqual(f0, (2, 0, -1))
        self.assertGreater(r0, 0.5)
        self.assertGreater(r0, 2 * r1)

    def test_face_plane(self):
        (r0, f0), (r1, _) = self.bands(cut_by((0, 1, 0), 1.0))[:2]
        self.assertEqual(f0, (0, 1, 0))
        self.assertGreater(r0, 2 * r1)

    def test_scattered_damage_concentrates_nowhere(self):
        broken = scattered(0.3, 5)
        r0 = self.bands(broken)[0][0]
        self.assertLess(r0, 4 / np.sqrt(np.count_nonzero(broken)))

    def test_families_are_primitive_with_one_sign(self):
        fams = [f for _, f in self.bands(cut_by((1, 0, 0), 1.0))]
        self.assertEqual(len(fams), len(set(fams)))
        self.assertNotIn((2, 0, 0), fams)
        self.assertNotIn((-1, 0, 0), fams)
        # {-2..2}³ has 124 nonzero vectors, 26 of them all even (gcd 2): 98 primitive, 49 pairs ±.
        self.assertEqual(len(fams), 49)

    def test_reads_results_h5(self):
        import tempfile
        import h5py
        cell = np.array([4.0, 5.0, 6.0])
        x = np.array([[1.0, 1.0, 1.0], [3.5, 1.0, 1.0], [1.0, 4.5, 5.5]])
        ends = np.array([[0, 1], [2, 0]])  # links/nodes: rows of nodes/x
        shift = np.array([[-1, 0, 0], [0, -1, -1]])
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "results.h5")
            with h5py.File(path, "w") as f:
                f.attrs["cell"], f.attrs["last_step"] = cell, 3
                f["nodes/x"] = x
                f["links/nodes"], f["links/shift"] = ends, shift
                f["links"].attrs["history_names_1"] = np.bytes_("kappa,omega")
                f["steps/000003/history"] = np.array([[1e-4, 0.25], [2e-4, 0.95]])
            a, b, omega, c, step = cp.read_links_h5(path)
        self.assertEqual(step, 3)
        np.testing.assert_allclose(a, [[1, 1, 1], [1, 4.5, 5.5]])
        np.testing.assert_allclose(b, [[3.5 - 4 - 1, 0, 0], [0, 1 - 5 - 4.5, 1 - 6 - 5.5]])
        np.testing.assert_allclose(omega, [0.25, 0.95])
        np.testing.assert_allclose(c, cell)


if __name__ == "__main__":
    unittest.main()
