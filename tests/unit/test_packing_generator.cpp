// The jamming generator on small packings: geometry checked against
// brute-force O(N²) oracles, determinism, seed sensitivity, the file round
// trip, and the jamming end point (isostatic contacts).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "packing/generator.hpp"
#include "packing/packing_io.hpp"
#include "temp_paths.hpp"

using namespace linkfem;

namespace {

/// Pairs (i < j, every periodic image k ∈ {−1, 0, 1}³) with centre distance
/// L <= limit, or with `tol`: L <= (r_i + r_j)(1 + tol) (the contacts of
/// unequal spheres). Valid while the limit is below C (images beyond the
/// first are farther).
std::int64_t brute_pairs(const Packing& p, double limit, double tol = -1) {
  std::int64_t count = 0;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j)
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b)
          for (int c = -1; c <= 1; ++c) {
            const Eigen::Vector3d shift(a * p.cell[0], b * p.cell[1], c * p.cell[2]);
            if ((p.x[j] + shift - p.x[i]).norm() <= (tol < 0 ? limit : (p.r[i] + p.r[j]) * (1 + tol))) ++count;
          }
  return count;
}

/// Smallest centre distance over all pairs and images, divided by r_i + r_j.
double brute_min_ratio(const Packing& p) {
  double best = 1e300;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j)
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b)
          for (int c = -1; c <= 1; ++c) {
            const Eigen::Vector3d shift(a * p.cell[0], b * p.cell[1], c * p.cell[2]);
            best = std::min(best, (p.x[j] + shift - p.x[i]).norm() / (p.r[i] + p.r[j]));
          }
  return best;
}

GeneratorOptions small(std::uint64_t seed, double radius = 1.0) {
  GeneratorOptions o;
  o.n = 200;
  o.seed = seed;
  o.radius = radius;
  return o;
}

}  // namespace

TEST(PackingGenerator, SmallPackingIsJammedAndClean) {
  GeneratorReport rep;
  const Packing p = generate_packing(small(1, 1.5), &rep);
  ASSERT_EQ(p.size(), 200u);
  // Cubic cell, every centre in [0, C), every radius R.
  EXPECT_EQ(p.cell[0], p.cell[1]);
  EXPECT_EQ(p.cell[0], p.cell[2]);
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.r[i], 1.5);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(p.x[i][k], 0.0);
      EXPECT_LT(p.x[i][k], p.cell[k]);
    }
  }
  // φ = 4πNR³/(3C³) recomputed by hand equals the report.
  const double c = p.cell[0];
  EXPECT_NEAR(rep.phi, 4 * M_PI * 200 * 1.5 * 1.5 * 1.5 / (3 * c * c * c), 1e-14);
  EXPECT_EQ(rep.cell, c);
  // No pair closer than 2R(1 − tol), tol = the clean-up limit (overlap/R ≤
  // 1e-3 means d/(2R) ≥ 1 − 5e-4).
  const double ratio = brute_min_ratio(p);
  EXPECT_GE(ratio, 1 - 0.5e-3 - 1e-12);
  EXPECT_NEAR(ratio, rep.touching.min_distance_ratio, 1e-12);
  EXPECT_LE(rep.touching.max_overlap, 1e-3 + 1e-12);
  // Dense and jammed: random close packing of a small cell, and the contact
  // network of the non-rattlers at least isostatic (N_c >= 3(N' − 1) + 1,
  // so z >= 6 − 4/N') and not far above.
  EXPECT_GT(rep.phi, 0.60);
  EXPECT_LT(rep.phi, 0.68);
  const double others = 200.0 - rep.jammed.rattlers;
  EXPECT_GE(rep.jammed.z_nonrattler, 6 - 4 / others - 0.1);
  EXPECT_LT(rep.jammed.z_nonrattler, 6.4);
  EXPECT_LT(rep.jammed.rattlers, 30);
  // The touching pairs found by the oracle at 2R(1 + 1e-3) are those reported.
  EXPECT_EQ(brute_pairs(p, 2 * 1.5 * (1 + 1e-3)), rep.touching.contacts);
}

TEST(PackingGenerator, SameSeedSameBitsOtherSeedOtherPacking) {
  const Packing a = generate_packing(small(5));
  const Packing b = generate_packing(small(5));
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.cell, b.cell);
  for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.x[i], b.x[i]) << i;  // bit for bit
  const Packing c = generate_packing(small(6));
  EXPECT_NE(a.cell[0], c.cell[0]);
  int same = 0;
  for (size_t i = 0; i < a.size(); ++i) same += (a.x[i] - c.x[i]).norm() < 1e-6;
  EXPECT_LT(same, 5);
}

TEST(PackingGenerator, FileRoundTripKeepsTheLinks) {
  const Packing p = generate_packing(small(2));
  const std::string path = linkfem::test::temp_path("generated_n200.txt").string();
  write_packing(path, p);
  const Packing q = read_packing(path);
  // Links of the model at I_R = 1.05: L <= 2·1.05·R over periodic images.
  const double limit = 2 * 1.05 * 1.0;
  const std::int64_t in_memory = brute_pairs(p, limit);
  EXPECT_EQ(brute_pairs(q, limit), in_memory);
  // At I_R = 1.05 a dense packing links each particle to about 7–9 others.
  EXPECT_GT(in_memory, 200 * 6 / 2);
  EXPECT_LT(in_memory, 200 * 10 / 2);
  EXPECT_EQ(q.cell, p.cell);
}

TEST(PackingGenerator, PolydisperseRadiiStayInRange) {
  GeneratorOptions o = small(3);
  o.polydispersity = 0.1;
  GeneratorReport rep;
  const Packing p = generate_packing(o, &rep);
  double lo = 1e9, hi = 0;
  for (double r : p.r) lo = std::min(lo, r), hi = std::max(hi, r);
  EXPECT_GE(lo, 0.9);
  EXPECT_LE(hi, 1.1);
  EXPECT_GT(hi - lo, 0.1);
  EXPECT_GE(brute_min_ratio(p), 1 - 0.5e-3 - 1e-12);
  EXPECT_NEAR(rep.phi, p.packing_fraction(), 1e-15);
}

TEST(PackingGenerator, BadOptionsAreInputErrors) {
  GeneratorOptions o = small(1);
  o.n = 5;
  EXPECT_THROW(generate_packing(o), InputError);
  o = small(1);
  o.radius = -1;
  EXPECT_THROW(generate_packing(o), InputError);
  o = small(1);
  o.polydispersity = 0.5;
  EXPECT_THROW(generate_packing(o), InputError);
}

TEST(PackingGenerator, FullerPackingIsJammedCleanAndDeterministic) {
  GeneratorOptions o = small(4);
  o.n = 300;
  o.radii = parse_radii_spec("fuller 1 4", "test");
  GeneratorReport rep;
  const Packing p = generate_packing(o, &rep);
  ASSERT_EQ(p.size(), 300u);
  // The written radii are exactly the sampled ones (the first draws of the seed's stream).
  PackingRng rng(4);
  std::vector<double> drawn(300), written = p.r;
  for (auto& r : drawn) r = o.radii.sample_radius(rng);
  std::sort(drawn.begin(), drawn.end());
  std::sort(written.begin(), written.end());
  EXPECT_EQ(drawn, written);
  EXPECT_GE(written.front(), 0.5);
  EXPECT_LE(written.back(), 2.0);
  EXPECT_GT(written.back() / written.front(), 3);  // the size ratio is used
  // φ = Σ (4/3)π r³ / C³, here, against the report; the classes add up to it.
  double vs = 0;
  for (double r : p.r) vs += 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(rep.phi, vs / p.cell.prod(), 1e-14);
  ASSERT_EQ(rep.classes.size(), 4u);
  double phi_sum = 0, contacts2 = 0;
  std::int64_t count = 0;
  for (const auto& c : rep.classes) {
    double v = 0;
    std::int64_t m = 0;
    for (double r : p.r)
      if (r >= c.r_lo && (r < c.r_hi || (&c == &rep.classes.back() && r <= c.r_hi)))
        v += 4.0 / 3.0 * M_PI * r * r * r, ++m;
    EXPECT_EQ(c.count, m);
    EXPECT_NEAR(c.phi, v / p.cell.prod(), 1e-14);
    phi_sum += c.phi, count += c.count, contacts2 += c.z * c.count;
  }
  EXPECT_EQ(count, 300);
  EXPECT_NEAR(phi_sum, rep.phi, 1e-14);
  EXPECT_NEAR(contacts2, 2.0 * rep.jammed.contacts, 1e-9);
  // Small spheres fill the gaps of the large ones: denser than equal spheres'
  // random close packing, and the large ones carry more contacts.
  EXPECT_GT(rep.phi, 0.655);
  EXPECT_LT(rep.phi, 0.75);
  EXPECT_GT(rep.classes.back().z, rep.classes.front().z + 3);
  // Overlaps: every pair at d >= (r_i + r_j)(1 − 5e-4), i.e. overlap/R_ij <= 1e-3.
  const double ratio = brute_min_ratio(p);
  EXPECT_GE(ratio, 1 - 0.5e-3 - 1e-12);
  EXPECT_NEAR(ratio, rep.touching.min_distance_ratio, 1e-12);
  EXPECT_EQ(brute_pairs(p, 0, 1e-3), rep.touching.contacts);
  // Jammed: the non-rattlers' network near isostatic (N_c >= 3(N' − 1) + 1),
  // within the residual the bounded final relaxation leaves.
  const double others = 300.0 - rep.jammed.rattlers;
  EXPECT_GE(rep.jammed.z_nonrattler, 6 - 4 / others - 0.15);
  EXPECT_LT(rep.jammed.z_nonrattler, 6.4);
  // Same seed, same bits.
  const Packing q = generate_packing(o);
  EXPECT_EQ(q.cell, p.cell);
  EXPECT_EQ(q.r, p.r);
  for (size_t i = 0; i < p.size(); ++i) ASSERT_EQ(q.x[i], p.x[i]) << i;
}

TEST(PackingGenerator, SizeDistributionExcludesPolydispersity) {
  GeneratorOptions o = small(1);
  o.radii = parse_radii_spec("uniform 0.5 1", "test");
  o.polydispersity = 0.1;
  EXPECT_THROW(generate_packing(o), InputError);
}
