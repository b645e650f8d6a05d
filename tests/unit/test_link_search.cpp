// Link search (docs/model.md §1–2) against an O(N²) brute force over the images
// k ∈ {−2..2}³, and rattler removal on hand-made graphs.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "model/link_search.hpp"
#include "model/rattlers.hpp"
#include "util/error.hpp"

namespace linkfem {
namespace {

using Key = std::tuple<Index, Index, int, int, int>;

Packing random_packing(int n, const Vec3& cell, double rmin, double rmax, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> u(0, 1), r(rmin, rmax);
  Packing p;
  p.cell = cell;
  for (int a = 0; a < n; ++a) {
    p.x.emplace_back(u(g) * cell.x(), u(g) * cell.y(), u(g) * cell.z());
    p.r.push_back(r(g));
  }
  return p;
}

/// Every pair i ≤ j through every image k ∈ {−2..2}³ with L ≤ I_R (r_i + r_j);
/// a particle with its own image only once (k and −k are the same link).
std::map<Key, LinkEdge> brute_force(const Packing& p, double ratio) {
  std::map<Key, LinkEdge> out;
  const Index n = Index(p.size());
  for (Index i = 0; i < n; ++i)
    for (Index j = i; j < n; ++j)
      for (int kx = -2; kx <= 2; ++kx)
        for (int ky = -2; ky <= 2; ++ky)
          for (int kz = -2; kz <= 2; ++kz) {
            const Eigen::Vector3i k(kx, ky, kz);
            if (i == j && (k.isZero() || std::make_tuple(kx, ky, kz) < std::make_tuple(0, 0, 0))) continue;
            const Vec3 b = p.x[j] + k.cast<double>().cwiseProduct(p.cell) - p.x[i];
            if (b.norm() <= ratio * (p.r[i] + p.r[j])) out[{i, j, kx, ky, kz}] = {i, j, k, b, b.norm()};
          }
  return out;
}

void expect_same_links(const Packing& p, double ratio, int* multi_image_pairs = nullptr) {
  const auto found = find_links_whole_packing(p, ratio);
  const auto expect = brute_force(p, ratio);
  std::map<Key, LinkEdge> got;
  for (const auto& e : found) {
    const Key key{e.i, e.j, e.shift.x(), e.shift.y(), e.shift.z()};
    EXPECT_TRUE(got.emplace(key, e).second) << "link found twice: " << e.i << " " << e.j << " " << e.shift.transpose();
    EXPECT_LE(e.i, e.j);
  }
  EXPECT_EQ(got.size(), expect.size());
  for (const auto& [key, e] : expect) {
    auto it = got.find(key);
    if (it == got.end()) {
      ADD_FAILURE() << "missing link " << e.i << " " << e.j << " shift " << e.shift.transpose() << " L " << e.length;
      continue;
    }
    EXPECT_NEAR((it->second.branch - e.branch).norm(), 0, 1e-12);
    EXPECT_NEAR(it->second.length, e.length, 1e-12);
  }
  for (const auto& [key, e] : got)
    if (!expect.count(key)) ADD_FAILURE() << "extra link " << e.i << " " << e.j << " shift " << e.shift.transpose();
  // Deterministic order: by i, then j, then shift.
  EXPECT_TRUE(std::is_sorted(found.begin(), found.end(), [](const LinkEdge& a, const LinkEdge& b) {
    return std::make_tuple(a.i, a.j, a.shift.x(), a.shift.y(), a.shift.z()) <
           std::make_tuple(b.i, b.j, b.shift.x(), b.shift.y(), b.shift.z());
  }));
  if (multi_image_pairs) {
    std::map<std::pair<Index, Index>, int> count;
    for (const auto& e : found) ++count[{e.i, e.j}];
    *multi_image_pairs = int(std::count_if(count.begin(), count.end(), [](auto& c) { return c.second > 1; }));
  }
}

TEST(LinkSearch, MatchesBruteForceInALargeCell) {
  // Many cells of the cell list per side (nc ≥ 3), equal radii, I_R = 1.05 and 1.6.
  const Packing p = random_packing(300, Vec3(12, 12, 12), 1.0, 1.0, 1);
  expect_same_links(p, 1.05);
  expect_same_links(p, 1.6);
}

TEST(LinkSearch, MatchesBruteForcePolydisperseNonCubic) {
  // Uneven sides: 1, 2 and several cell-list cells along the three axes.
  const Packing p = random_packing(120, Vec3(3.5, 6.1, 13.0), 0.5, 0.8, 2);
  expect_same_links(p, 1.2);
}

TEST(LinkSearch, SeveralImagesOfOnePairWhenCutoffAboveHalfCell) {
  // Cutoff 2·I_R·R = 2.2 > C/2 = 1.5 (but < C): one pair can be linked both
  // directly and through an image; each image within range is its own link.
  const Packing p = random_packing(25, Vec3(3.0, 3.0, 3.0), 1.0, 1.0, 3);
  int multi = 0;
  expect_same_links(p, 1.1, &multi);
  EXPECT_GT(multi, 0) << "this case is meant to exercise pairs linked through several images";
}

TEST(LinkSearch, TwoParticlesByHand) {
  // C = 3, R = 1, particles 1.0 apart along x: direct link (L = 1) and the
  // image at −C (L = 2); the +C image is at 4 (out of range 2·1.0·1 = 2).
  Packing p;
  p.cell = Vec3(3, 3, 3);
  p.x = {Vec3(1.0, 1.5, 1.5), Vec3(2.0, 1.5, 1.5)};
  p.r = {1.0, 1.0};
  const auto links = find_links_whole_packing(p, 1.0);
  ASSERT_EQ(links.size(), 2u);
  EXPECT_EQ(links[0].shift, Eigen::Vector3i(-1, 0, 0));
  EXPECT_NEAR(links[0].length, 2.0, 1e-15);
  EXPECT_NEAR(links[0].branch.x(), -2.0, 1e-15);
  EXPECT_EQ(links[1].shift, Eigen::Vector3i(0, 0, 0));
  EXPECT_NEAR(links[1].length, 1.0, 1e-15);
}

TEST(LinkSearch, TooSmallCellIsAnInputError) {
  // Cutoff 2·I_R·R = 2.4 ≥ min C = 2.4 (the y side): refused with a clear message.
  const Packing p = random_packing(10, Vec3(5.0, 2.4, 5.0), 1.0, 1.0, 4);
  try {
    find_links_whole_packing(p, 1.2);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cell size"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(find_links_whole_packing(p, 1.19));
}

TEST(LinkSearch, EmptyPackingHasNoLinks) {
  Packing p;
  p.cell = Vec3(1, 1, 1);
  EXPECT_TRUE(find_links_whole_packing(p, 1.0).empty());
}

LinkEdge edge(Index i, Index j) { return {std::min(i, j), std::max(i, j), {0, 0, 0}, Vec3(1, 0, 0), 1.0}; }

TEST(Rattlers, ChainIsPeeledFromItsEndIsolatedRemovedTwoLinkKept) {
  // Core: K4 on 0..3 (degree 3 each). Chain 3–4–5–6: 6 has one link, removing
  // it leaves 5 with one, then 4. Particle 7 has no link. Particle 8 has two
  // links (to 0 and 1): kept, counted as a two-link particle.
  std::vector<LinkEdge> links = {edge(0, 1), edge(0, 2), edge(0, 3), edge(1, 2), edge(1, 3), edge(2, 3),
                                 edge(3, 4), edge(4, 5), edge(5, 6), edge(0, 8), edge(1, 8)};
  const auto kept_expect = std::vector<LinkEdge>(links.begin(), links.begin() + 6);
  const RattlerReport rep = remove_rattlers(9, links);
  const std::vector<bool> active = {true, true, true, true, false, false, false, false, true};
  EXPECT_EQ(rep.active, active);
  EXPECT_EQ(rep.n_removed, 4);
  EXPECT_EQ(rep.n_links_removed, 3);
  EXPECT_EQ(rep.n_two_link, 1);
  ASSERT_EQ(links.size(), 8u);
  for (size_t e = 0; e < 6; ++e) {  // survivors keep their order
    EXPECT_EQ(links[e].i, kept_expect[e].i);
    EXPECT_EQ(links[e].j, kept_expect[e].j);
  }
  EXPECT_EQ(links[6].j, 8);
  EXPECT_EQ(links[7].j, 8);
}

TEST(Rattlers, AChainAloneDisappearsEntirely) {
  // 0–1–2–3: both ends go, then their neighbours: nothing is left.
  std::vector<LinkEdge> links = {edge(0, 1), edge(1, 2), edge(2, 3)};
  const RattlerReport rep = remove_rattlers(4, links);
  EXPECT_EQ(rep.n_removed, 4);
  EXPECT_EQ(rep.n_links_removed, 3);
  EXPECT_TRUE(links.empty());
}

TEST(Rattlers, RingIsKept) {
  // A ring: every particle has exactly two links, none is a rattler by the
  // "0 or 1 link" rule (each has one free rotation, counted).
  std::vector<LinkEdge> links = {edge(0, 1), edge(1, 2), edge(2, 0)};
  const RattlerReport rep = remove_rattlers(3, links);
  EXPECT_EQ(rep.n_removed, 0);
  EXPECT_EQ(rep.n_two_link, 3);
  EXPECT_EQ(links.size(), 3u);
}

TEST(Rattlers, DoubleLinkThroughTwoImagesCountsTwice) {
  // Particle 2 is linked to particle 0 directly and through an image: two
  // links, so it is kept (two-link), although it has only one neighbour.
  std::vector<LinkEdge> links = {edge(0, 1), edge(1, 3), edge(0, 3), edge(0, 2), edge(0, 2)};
  links.back().shift = Eigen::Vector3i(1, 0, 0);
  const RattlerReport rep = remove_rattlers(4, links);
  EXPECT_EQ(rep.n_removed, 0);
  EXPECT_EQ(rep.n_two_link, 3);  // 1, 2, 3 have two links; 0 has four
}

}  // namespace
}  // namespace linkfem
