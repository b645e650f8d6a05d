#include "packing/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "packing/parallel.hpp"

namespace linkfem {

void NeighborList::build(const std::vector<Eigen::Vector3d>& x, const Eigen::Vector3d& box,
                         double rc, int threads) {
  if (!(rc < 0.5 * box.minCoeff()))
    throw std::logic_error("NeighborList: cutoff must be below half the box");
  cutoff = rc;
  const std::size_t n = x.size();
  // Cells of side >= rc, so all neighbours of a particle lie in its cell and
  // the adjacent ones. With fewer than 3 cells along an axis the adjacent
  // cells repeat, so only the distinct ones are visited.
  int nc[3];
  for (int k = 0; k < 3; ++k) nc[k] = std::max(1, static_cast<int>(std::floor(box[k] / rc)));
  const std::int64_t ncell = static_cast<std::int64_t>(nc[0]) * nc[1] * nc[2];
  std::vector<std::int32_t> cell_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    int c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = std::min(nc[k] - 1, std::max(0, static_cast<int>(x[i][k] / box[k] * nc[k])));
    cell_of[i] = static_cast<std::int32_t>((static_cast<std::int64_t>(c[0]) * nc[1] + c[1]) * nc[2] + c[2]);
  }
  // Counting sort: particles of a cell stay in increasing index order.
  std::vector<std::int64_t> cstart(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cstart[cell_of[i] + 1];
  std::partial_sum(cstart.begin(), cstart.end(), cstart.begin());
  std::vector<std::int32_t> members(n);
  {
    std::vector<std::int64_t> fill(cstart.begin(), cstart.end() - 1);
    for (std::size_t i = 0; i < n; ++i) members[fill[cell_of[i]]++] = static_cast<std::int32_t>(i);
  }
  std::vector<int> offs[3];
  for (int k = 0; k < 3; ++k) {
    if (nc[k] >= 3)
      offs[k] = {-1, 0, 1};
    else if (nc[k] == 2)
      offs[k] = {0, 1};
    else
      offs[k] = {0};
  }
  const double rc2 = rc * rc;
  // visit(i, emit) calls emit(j) for each neighbour j of i, in a fixed order.
  auto visit = [&](std::size_t i, auto&& emit) {
    const std::int64_t c = cell_of[i];
    const int cz = static_cast<int>(c % nc[2]);
    const int cy = static_cast<int>((c / nc[2]) % nc[1]);
    const int cx = static_cast<int>(c / (static_cast<std::int64_t>(nc[1]) * nc[2]));
    for (int ox : offs[0])
      for (int oy : offs[1])
        for (int oz : offs[2]) {
          const int qx = (cx + ox + nc[0]) % nc[0], qy = (cy + oy + nc[1]) % nc[1],
                    qz = (cz + oz + nc[2]) % nc[2];
          const std::int64_t q = (static_cast<std::int64_t>(qx) * nc[1] + qy) * nc[2] + qz;
          for (std::int64_t m = cstart[q]; m < cstart[q + 1]; ++m) {
            const std::int32_t j = members[m];
            if (static_cast<std::size_t>(j) == i) continue;
            if (min_image(x[j] - x[i], box).squaredNorm() < rc2) emit(j);
          }
        }
  };
  // Two passes (count, then fill) so the rows can be written in parallel.
  start.assign(n + 1, 0);
  const std::size_t nb = block_count(n);
  parallel_blocks(nb, threads, [&](std::size_t b) {
    const std::size_t lo = b * kPackingBlock, hi = std::min(n, lo + kPackingBlock);
    for (std::size_t i = lo; i < hi; ++i) {
      std::int64_t cnt = 0;
      visit(i, [&](std::int32_t) { ++cnt; });
      start[i + 1] = cnt;
    }
  });
  std::partial_sum(start.begin(), start.end(), start.begin());
  nbr.resize(static_cast<std::size_t>(start[n]));
  parallel_blocks(nb, threads, [&](std::size_t b) {
    const std::size_t lo = b * kPackingBlock, hi = std::min(n, lo + kPackingBlock);
    for (std::size_t i = lo; i < hi; ++i) {
      std::int64_t pos = start[i];
      visit(i, [&](std::int32_t j) { nbr[pos++] = j; });
    }
  });
}

namespace {
/// Spread the low 21 bits of v to every third bit (for a 63-bit Morton key).
std::uint64_t spread3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace

std::vector<std::int32_t> morton_order(const std::vector<Eigen::Vector3d>& x,
                                       const Eigen::Vector3d& box, double h) {
  const std::size_t n = x.size();
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t k = 0;
    for (int d = 0; d < 3; ++d) {
      const double c = std::floor(std::clamp(x[i][d] / box[d], 0.0, 1.0) * box[d] / h);
      k |= spread3(static_cast<std::uint64_t>(std::max(0.0, c))) << d;
    }
    key[i] = k;
  }
  std::vector<std::int32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  // Ties broken by index: the order is fully determined by the positions.
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
    return key[a] != key[b] ? key[a] < key[b] : a < b;
  });
  return order;
}

}  // namespace linkfem
