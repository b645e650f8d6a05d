// Contact statistics, rattler peeling, neighbour lists and the soft-sphere
// forces, against lattices and hand-built graphs whose answers are known.
#include <gtest/gtest.h>

#include <cmath>

#include "packing/contacts.hpp"
#include "packing/neighbor_list.hpp"
#include "packing/rng.hpp"
#include "packing/soft_spheres.hpp"

using namespace linkfem;

namespace {

/// n×n×n simple cubic lattice of spheres of radius R touching (spacing 2R).
Packing simple_cubic(int n, double R) {
  Packing p;
  p.cell = Eigen::Vector3d::Constant(2 * R * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        p.x.push_back(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5) * 2 * R);
        p.r.push_back(R);
      }
  return p;
}

/// n×n×n FCC cells (4 spheres each), nearest neighbours touching.
Packing fcc(int n, double R) {
  const double a = 2 * std::sqrt(2.0) * R;  // cubic cell side
  Packing p;
  p.cell = Eigen::Vector3d::Constant(a * n);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const auto& b : basis) {
          p.x.push_back(Eigen::Vector3d(i + b[0] + 0.25, j + b[1] + 0.25, k + b[2] + 0.25) * a);
          p.r.push_back(R);
        }
  return p;
}

}  // namespace

TEST(PackingContacts, SimpleCubicHasSixContactsEach) {
  const Packing p = simple_cubic(4, 0.5);
  EXPECT_NEAR(p.packing_fraction(), M_PI / 6, 1e-14);
  const ContactStats st = contact_stats(p, 1e-3);
  EXPECT_EQ(st.contacts, 3 * 64);
  EXPECT_DOUBLE_EQ(st.z_all, 6.0);
  EXPECT_EQ(st.rattlers, 0);
  EXPECT_DOUBLE_EQ(st.z_nonrattler, 6.0);
  EXPECT_NEAR(st.min_distance_ratio, 1.0, 1e-14);
  EXPECT_LT(st.max_overlap, 1e-13);
}

TEST(PackingContacts, FccHasTwelveContactsEach) {
  const Packing p = fcc(3, 1.0);
  EXPECT_NEAR(p.packing_fraction(), M_PI / (3 * std::sqrt(2.0)), 1e-14);  // 0.7405
  const ContactStats st = contact_stats(p, 1e-3);
  EXPECT_EQ(st.contacts, 6 * 108);
  EXPECT_DOUBLE_EQ(st.z_nonrattler, 12.0);
  // Squeezed by 1e-4: every contact overlaps by 1e-4 × 2R, i.e. 2e-4 R.
  Packing q = p;
  q.cell *= 1 - 1e-4;
  for (auto& x : q.x) x *= 1 - 1e-4;
  const ContactStats sq = contact_stats(q, 0.0);
  EXPECT_EQ(sq.contacts, 6 * 108);
  EXPECT_NEAR(sq.mean_overlap, 2e-4, 1e-12);
  EXPECT_NEAR(sq.max_overlap, 2e-4, 1e-12);
  // Spread by 1e-4: no contact at tolerance 0, all of them at 1e-3 in the
  // gap bin [1e-5, 1e-4] (the gap is 1e-4 relative, rounding may put it just below).
  Packing s = p;
  s.cell *= 1 + 1e-4;
  for (auto& x : s.x) x *= 1 + 1e-4;
  EXPECT_EQ(contact_stats(s, 0.0).contacts, 0);
  const ContactStats sp = contact_stats(s, 1e-3);
  EXPECT_EQ(sp.contacts, 6 * 108);
  std::int64_t in_decade = 0;
  for (const auto& g : sp.gaps)
    if (g.lo >= 1e-5 - 1e-20 && g.hi <= 1e-3 + 1e-20) in_decade += g.count;
  EXPECT_EQ(in_decade, 6 * 108);
}

TEST(PackingContacts, RattlersArePeeledInCascade) {
  using Pairs = std::vector<std::pair<std::int32_t, std::int32_t>>;
  // K5 (every node has 4 contacts) plus node 5 touching three of them.
  Pairs k5;
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j) k5.emplace_back(i, j);
  Pairs a = k5;
  a.insert(a.end(), {{5, 0}, {5, 1}, {5, 2}});
  const std::vector<bool> ra = find_rattlers(6, a);
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(ra[i]) << i;
  EXPECT_TRUE(ra[5]);
  // K5 less the edge 0–1: 0 and 1 have 3 contacts, and removing them leaves
  // 2, 3, 4 with 2 each: all five are rattlers.
  Pairs b(k5.begin() + 1, k5.end());
  const std::vector<bool> rb = find_rattlers(5, b);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(rb[i]) << i;
}

TEST(PackingContacts, NeighborListMatchesBruteForce) {
  // Random points; a box of 2.5 cutoffs has only 2 cells per axis, which the
  // list must handle without listing a pair twice.
  for (double side : {2.5, 7.3}) {
    PackingRng rng(7);
    const Eigen::Vector3d box(side, side * 1.1, side * 1.3);
    std::vector<Eigen::Vector3d> x(300);
    for (auto& xi : x) xi = Eigen::Vector3d(rng.uniform(), rng.uniform(), rng.uniform()).cwiseProduct(box);
    NeighborList nl;
    nl.build(x, box, 1.0, 2);
    std::int64_t brute = 0;
    for (size_t i = 0; i < x.size(); ++i)
      for (size_t j = 0; j < x.size(); ++j)
        if (i != j && min_image(x[j] - x[i], box).norm() < 1.0) ++brute;
    EXPECT_EQ(static_cast<std::int64_t>(nl.nbr.size()), brute) << side;
    // Each entry's image code gives the minimum image without rounding.
    const auto shift = image_shifts(box);
    ASSERT_EQ(nl.image.size(), nl.nbr.size());
    for (size_t i = 0; i < x.size(); ++i)
      for (auto m = nl.start[i]; m < nl.start[i + 1]; ++m) {
        const Eigen::Vector3d d = min_image(x[nl.nbr[m]] - x[i], box);
        EXPECT_LT(d.norm(), 1.0);
        EXPECT_LT((x[nl.nbr[m]] + shift[nl.image[m]] - x[i] - d).norm(), 1e-12 * side);
      }
  }
}

TEST(PackingContacts, SoftSphereForcesOnCompressedFcc) {
  // FCC squeezed so each of the 12 contacts overlaps by δ: forces cancel by
  // symmetry, U = N·6·δ²/2, virial = N·6·δ·(σ − δ).
  const Packing p = fcc(3, 0.5);
  const double s = 1 - 1e-3;
  SoftSpheres ss;
  ss.box = p.cell * s;
  for (const auto& x : p.x) ss.x.push_back(x * s);
  ss.r = p.r;
  ss.v.assign(ss.size(), Eigen::Vector3d::Zero());
  ss.f.assign(ss.size(), Eigen::Vector3d::Zero());
  ss.skin = 0.2;
  ss.rebuild();
  const ForceSums fs = compute_forces(ss);
  const double delta = 1.0 - s;  // σ = 1
  const double n = static_cast<double>(ss.size());
  EXPECT_EQ(fs.contacts, 6 * 108);
  EXPECT_NEAR(fs.energy, n * 6 * delta * delta / 2, 1e-12);
  EXPECT_NEAR(fs.virial, n * 6 * delta * (1 - delta), 1e-10);
  EXPECT_NEAR(fs.overlap_max, delta, 1e-12);
  EXPECT_LT(std::sqrt(fs.f2 / n), 1e-12);
}

TEST(PackingContacts, ForcesDoNotDependOnThreads) {
  PackingRng rng(3);
  SoftSpheres a;
  a.box = Eigen::Vector3d::Constant(30);
  for (int i = 0; i < 20000; ++i) {
    a.x.push_back(Eigen::Vector3d(rng.uniform(), rng.uniform(), rng.uniform()) * 30);
    a.r.push_back(0.5);
  }
  a.v.assign(a.size(), Eigen::Vector3d::Constant(0.1));
  a.f.assign(a.size(), Eigen::Vector3d::Zero());
  SoftSpheres b = a;
  a.threads = 1;
  b.threads = 3;
  a.rebuild();
  b.rebuild();
  const ForceSums fa = compute_forces(a), fb = compute_forces(b);
  EXPECT_EQ(fa.energy, fb.energy);  // bit for bit
  EXPECT_EQ(fa.f2, fb.f2);
  EXPECT_EQ(fa.fv, fb.fv);
  EXPECT_GT(fa.contacts, 0);
  for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.f[i], b.f[i]);
}
