// The distributed set-up on P ranks against an independent serial reference:
// the whole-packing link search and the queue-based rattler removal, run on
// every rank. Rank 0 alone is given the packing, as in a run of `linkfem`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <set>
#include <tuple>
#include <vector>

#include "cell_fixtures.hpp"
#include "elements/particle_link.hpp"
#include "model/build_model.hpp"
#include "model/rattlers.hpp"
#include "packing/packing_io.hpp"
#include "petsc_test_main.hpp"
#include "util/record_exchange.hpp"

namespace linkfem {
namespace {

const std::string kPacking = std::string(LINKFEM_TEST_DATA) + "/yade_N400_s1.txt";

int rank_of(MPI_Comm c) {
  int r = 0;
  MPI_Comm_rank(c, &r);
  return r;
}

int size_of(MPI_Comm c) {
  int s = 1;
  MPI_Comm_size(c, &s);
  return s;
}

/// The serial reference: kept links in (i, j, shift) order, and the report.
struct Reference {
  std::vector<LinkEdge> links;
  RattlerReport rattlers;
};

Reference reference(const Packing& p, double ratio) {
  Reference r;
  r.links = find_links_whole_packing(p, ratio);
  r.rattlers = remove_rattlers(Index(p.size()), r.links);
  return r;
}

/// One link as every rank sees it after an all-gather.
struct GatheredLink {
  std::int64_t gid, pi, pj;
  int shift[3];
  double branch[3], area;
};

struct GatheredNode {
  std::int64_t node, particle;
  double x[3], r;
};

template <class T>
std::vector<T> all_gather(const std::vector<T>& mine, MPI_Comm comm) {
  std::vector<std::vector<T>> to(size_of(comm), mine);
  return exchange_records(to, comm);
}

/// Every rank's links, on every rank, by global id; the image from the end positions.
std::vector<GatheredLink> all_links(const Model& m) {
  std::vector<GatheredLink> mine;
  for (const auto& l : m.links) {
    const auto nd = l.element->nodes();
    const Vec3 b = 2.0 * l.element->link().half_branch();
    GatheredLink g{l.global_id, m.particle(nd[0]), m.particle(nd[1]), {0, 0, 0}, {b.x(), b.y(), b.z()},
                   l.element->link().area()};
    const Vec3 k = (m.x(nd[0]) + b - m.x(nd[1])).cwiseQuotient(m.cell);
    for (int d = 0; d < 3; ++d) g.shift[d] = int(std::lround(k[d]));
    mine.push_back(g);
  }
  std::vector<GatheredLink> all = all_gather(mine, m.comm);
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.gid < b.gid; });
  return all;
}

Model build_from_rank0(Packing p, double ratio, PartitionMethod method = PartitionMethod::Metis) {
  if (rank_of(PETSC_COMM_WORLD) != 0) p.x.clear(), p.r.clear(), p.cell = Vec3::Zero();
  return build_model(test::make_input(p, ratio, 1.0, 0.25), PETSC_COMM_WORLD, method);
}

class DistributedSetup : public ::testing::TestWithParam<std::tuple<double, PartitionMethod>> {};

TEST_P(DistributedSetup, SameLinksNodesAndRattlersAsTheSerialReference) {
  const auto [ratio, method] = GetParam();
  const Packing p = read_packing(kPacking);
  const Reference ref = reference(p, ratio);
  const Model m = build_from_rank0(p, ratio, method);
  const int P = size_of(m.comm);

  // Counts.
  EXPECT_EQ(m.stats.n_input_particles, Index(p.size()));
  EXPECT_EQ(m.stats.n_rattlers, ref.rattlers.n_removed);
  EXPECT_EQ(m.stats.n_links_removed, ref.rattlers.n_links_removed);
  EXPECT_EQ(m.stats.n_two_link, ref.rattlers.n_two_link);
  EXPECT_EQ(m.stats.n_links, Index(ref.links.size()));
  EXPECT_EQ(m.n_particle_nodes, Index(p.size()) - ref.rattlers.n_removed);

  // Every kept link exactly once over the ranks, with its global id, ends, image and geometry.
  for (const auto& l : m.links) {
    const auto nd = l.element->nodes();
    EXPECT_GE(nd[0], m.owned_begin());  // the owner of the first end assembles it
    EXPECT_LT(nd[0], m.owned_particle_end());
    ASSERT_TRUE(m.knows(nd[1]));
  }
  const std::vector<GatheredLink> all = all_links(m);
  ASSERT_EQ(all.size(), ref.links.size());
  for (size_t g = 0; g < all.size(); ++g) {
    const LinkEdge& e = ref.links[g];
    ASSERT_EQ(all[g].gid, std::int64_t(g));
    EXPECT_EQ(all[g].pi, e.i);
    EXPECT_EQ(all[g].pj, e.j);
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(all[g].shift[d], e.shift[d]) << "link " << g;
      EXPECT_NEAR(all[g].branch[d], e.branch[d], 1e-14 * m.cell.maxCoeff());
    }
    EXPECT_DOUBLE_EQ(all[g].area, default_link_area(p.r[e.i], p.r[e.j]));
  }

  // Every kept particle owned by exactly one rank, at its input position;
  // within a rank in input order; ghosts carry the input data too.
  std::vector<GatheredNode> own;
  for (Index n = m.owned_begin(); n < m.owned_particle_end(); ++n) {
    const Vec3& x = m.x(n);
    own.push_back({n, m.particle(n), {x.x(), x.y(), x.z()}, m.radius(n)});
    if (n > m.owned_begin()) {
      EXPECT_LT(m.particle(n - 1), m.particle(n));
    }
  }
  for (Index g : m.ghost_nodes) {
    EXPECT_TRUE(g < m.owned_begin() || g >= m.owned_particle_end());
    EXPECT_EQ(m.x(g), p.x[m.particle(g)]);
    EXPECT_EQ(m.radius(g), p.r[m.particle(g)]);
  }
  const std::vector<GatheredNode> nodes = all_gather(own, m.comm);
  ASSERT_EQ(Index(nodes.size()), m.n_particle_nodes);
  std::set<std::int64_t> seen;
  for (size_t k = 0; k < nodes.size(); ++k) {
    EXPECT_EQ(nodes[k].node, std::int64_t(k));
    const Index a = nodes[k].particle;
    ASSERT_TRUE(ref.rattlers.active[a]) << "rattler " << a << " kept";
    EXPECT_TRUE(seen.insert(a).second);
    for (int d = 0; d < 3; ++d) EXPECT_EQ(nodes[k].x[d], p.x[a][d]);
    EXPECT_EQ(nodes[k].r, p.r[a]);
  }
  EXPECT_EQ(m.pinned_x, p.x[nodes[0].particle]);
  EXPECT_EQ(m.first_radius, p.r[nodes[0].particle]);

  // A balanced partition (both partitioners aim at ±3 %).
  for (int r = 0; r < P; ++r)
    EXPECT_LE(double(m.node_begin[r + 1] - m.node_begin[r]), 1.1 * double(m.n_particle_nodes) / P + 2) << "rank " << r;

  // Nothing of the size of the model on a rank: its nodes and its ghosts only.
  const Index n_own = m.owned_particle_end() - m.owned_begin();
  EXPECT_EQ(Index(m.local_x.size()), n_own + Index(m.ghost_nodes.size()));
  if (P > 1) {
    EXPECT_LT(m.local_x.size(), size_t(m.n_particle_nodes));
  }
}

// 1.0: a loose link set with many rattlers; 1.05: the study's; 1.3: dense,
// halo wider than a slab on 4 ranks. METIS on rank 0, PT-Scotch distributed.
INSTANTIATE_TEST_SUITE_P(Ratios, DistributedSetup,
                         ::testing::Combine(::testing::Values(1.0, 1.05, 1.3),
                                            ::testing::Values(PartitionMethod::Metis, PartitionMethod::PTScotch)));

TEST(DistributedSetupRattlers, ChainAcrossAllSlabsIsPeeledRoundByRound) {
  // Cell 20³, R = 1, touching spheres (L = 2 ≤ 1.001·2R):
  //  - a chain of 9 along x at y = z = 1 (x = 1, 3, …, 17; not closed through the
  //    boundary: 17 → 21 is 4 apart): peeled from both ends in 5 rounds, across
  //    every slab;
  //  - a ring of 10 along y at x = z = 10, closed through the boundary: kept;
  //  - a tail of 3 on the ring's first particle, along z (z = 12, 14, 16): peeled.
  Packing p;
  p.cell = Vec3::Constant(20.0);
  for (int k = 0; k < 9; ++k) p.x.emplace_back(1 + 2 * k, 1, 1);
  for (int k = 0; k < 10; ++k) p.x.emplace_back(10, 1 + 2 * k, 10);
  for (int k = 0; k < 3; ++k) p.x.emplace_back(10, 1, 12 + 2 * k);
  p.r.assign(p.x.size(), 1.0);
  const Model m = build_from_rank0(p, 1.001);
  EXPECT_EQ(m.stats.n_rattlers, 12);
  EXPECT_EQ(m.stats.n_links_removed, 8 + 3);
  EXPECT_EQ(m.stats.n_links, 10);
  EXPECT_EQ(m.stats.n_two_link, 10);
  EXPECT_EQ(m.stats.n_periodic_links, 1);
  EXPECT_EQ(m.n_particle_nodes, 10);
  for (Index n = m.owned_begin(); n < m.owned_particle_end(); ++n) {
    EXPECT_EQ(m.x(n).x(), 10.0);  // ring particles only
    EXPECT_EQ(m.x(n).z(), 10.0);
  }
}

TEST(DistributedSetupExplicitLinks, DeckOrderAndEndsKept) {
  // A 3×3×3 simple cubic cell with its 81 nearest-neighbour links given one by
  // one, +z first, then +y, then +x (not the search's order).
  std::string deck = "Analysis homogenization\nCell 3 3 3\nMaterial 1 LinkElastic kn 1 ks 0.25\n";
  auto id = [](int i, int j, int k) { return 9 * i + 3 * j + k + 1; };
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        deck += "Particle " + std::to_string(id(i, j, k)) + " coords " + std::to_string(i + 0.5) + " " +
                std::to_string(j + 0.5) + " " + std::to_string(k + 0.5) + " radius 0.5\n";
  struct Expected {
    long a, b;
    int shift[3];
  };
  std::vector<Expected> expected;
  int next = 1;
  for (int axis : {2, 1, 0})
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) {
          int to[3] = {i, j, k}, img[3] = {0, 0, 0};
          if (++to[axis] == 3) to[axis] = 0, img[axis] = 1;
          deck += "Link " + std::to_string(next++) + " particles " + std::to_string(id(i, j, k)) + " " +
                  std::to_string(id(to[0], to[1], to[2])) + " image " + std::to_string(img[0]) + " " +
                  std::to_string(img[1]) + " " + std::to_string(img[2]) + " material 1\n";
          expected.push_back({id(i, j, k) - 1, id(to[0], to[1], to[2]) - 1, {img[0], img[1], img[2]}});
        }
  ModelInput in = test::model_input_from_text(deck);
  if (rank_of(PETSC_COMM_WORLD) != 0) in.packing = Packing{};
  const Model m = build_model(in, PETSC_COMM_WORLD);
  const std::vector<GatheredLink> all = all_links(m);
  ASSERT_EQ(all.size(), expected.size());
  for (size_t g = 0; g < all.size(); ++g) {
    EXPECT_EQ(all[g].gid, std::int64_t(g));
    EXPECT_EQ(all[g].pi, expected[g].a) << "link " << g;
    EXPECT_EQ(all[g].pj, expected[g].b) << "link " << g;
    for (int d = 0; d < 3; ++d) EXPECT_EQ(all[g].shift[d], expected[g].shift[d]) << "link " << g;
    EXPECT_NEAR(std::abs(all[g].branch[0]) + std::abs(all[g].branch[1]) + std::abs(all[g].branch[2]), 1.0, 1e-12);
  }
  EXPECT_EQ(m.stats.n_rattlers, 0);
  EXPECT_EQ(m.stats.n_periodic_links, 27);  // one per row of three along each axis: 3 axes × 9 rows
}

}  // namespace
}  // namespace linkfem
