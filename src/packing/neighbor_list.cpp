#include "packing/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "packing/parallel.hpp"

namespace linkfem {

void NeighborList::build(const std::vector<Eigen::Vector3d>& x, const Eigen::Vector3d& box,
                         double rc, int threads, const std::vector<double>* radii, double skin) {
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
  const Eigen::Vector3d inv_box = box.cwiseInverse();
  // visit(i, emit) calls emit(j, code) for each neighbour j of i, in a fixed
  // order; code is j's image (see image_shifts).
  //
  // With at least 3 cells along every axis each adjacent cell is one image,
  // known from the wrap of its cell index, so the candidates of a cell are
  // tested against one shifted centre, from positions copied in cell order
  // (contiguous loads). Otherwise the image is found per candidate.
  const bool wide = nc[0] >= 3 && nc[1] >= 3 && nc[2] >= 3;
  std::vector<double> cxs, cys, czs, crs;
  if (wide) {
    cxs.resize(n), cys.resize(n), czs.resize(n);
    for (std::size_t m = 0; m < n; ++m)
      cxs[m] = x[members[m]][0], cys[m] = x[members[m]][1], czs[m] = x[members[m]][2];
    if (radii) {
      crs.resize(n);
      for (std::size_t m = 0; m < n; ++m) crs[m] = (*radii)[members[m]];
    }
  }
  // The squared listing distance of i and its candidate j.
  auto reach2 = [&](std::size_t i, double rj) {
    const double c = (*radii)[i] + rj + skin;
    return c * c;
  };
  const std::array<Eigen::Vector3d, 27> shifts = image_shifts(box);
  auto visit = [&](std::size_t i, auto&& emit) {
    const std::int64_t c = cell_of[i];
    const int cz = static_cast<int>(c % nc[2]);
    const int cy = static_cast<int>((c / nc[2]) % nc[1]);
    const int cx = static_cast<int>(c / (static_cast<std::int64_t>(nc[1]) * nc[2]));
    if (wide) {
      // wrap(q, n, s): the cell index back into [0, n) and the image digit
      // s (0: j seen one box below, 1: same, 2: one box above).
      auto wrap = [](int q, int nq, int& digit) {
        digit = q < 0 ? 0 : q >= nq ? 2 : 1;
        return q < 0 ? q + nq : q >= nq ? q - nq : q;
      };
      // The candidates of members[m0, m1), all seen through image `code`.
      auto scan = [&](std::int64_t m0, std::int64_t m1, int code) {
        const Eigen::Vector3d xi = x[i] - shifts[code];  // x_j + shift − x_i = x_j − xi
        for (std::int64_t m = m0; m < m1; ++m) {
          const double dx = cxs[m] - xi[0], dy = cys[m] - xi[1], dz = czs[m] - xi[2];
          const double d2 = dx * dx + dy * dy + dz * dz;
          if (d2 < rc2 && static_cast<std::size_t>(members[m]) != i && (!radii || d2 < reach2(i, crs[m])))
            emit(members[m], static_cast<std::uint8_t>(code));
        }
      };
      for (int ox = -1; ox <= 1; ++ox)
        for (int oy = -1; oy <= 1; ++oy) {
          int sx, sy, sz;
          const int qx = wrap(cx + ox, nc[0], sx), qy = wrap(cy + oy, nc[1], sy);
          const std::int64_t column = (static_cast<std::int64_t>(qx) * nc[1] + qy) * nc[2];
          if (cz >= 1 && cz + 1 < nc[2]) {
            // The three cells along z are consecutive in memory and seen
            // through one image: one loop over them (the same order as three;
            // a particle has about 2.4 candidates per cell, and each short
            // loop costs a mispredicted exit).
            scan(cstart[column + cz - 1], cstart[column + cz + 2], 9 * sx + 3 * sy + 1);
            continue;
          }
          for (int oz = -1; oz <= 1; ++oz) {
            const std::int64_t q = column + wrap(cz + oz, nc[2], sz);
            scan(cstart[q], cstart[q + 1], 9 * sx + 3 * sy + sz);
          }
        }
      return;
    }
    for (int ox : offs[0])
      for (int oy : offs[1])
        for (int oz : offs[2]) {
          const int qx = (cx + ox + nc[0]) % nc[0], qy = (cy + oy + nc[1]) % nc[1],
                    qz = (cz + oz + nc[2]) % nc[2];
          const std::int64_t q = (static_cast<std::int64_t>(qx) * nc[1] + qy) * nc[2] + qz;
          for (std::int64_t m = cstart[q]; m < cstart[q + 1]; ++m) {
            const std::int32_t j = members[m];
            if (static_cast<std::size_t>(j) == i) continue;
            // Positions lie in [0, box), so the image along each axis is
            // −1, 0 or +1 box: the code holds it, the shift is −box·n_k.
            double d2 = 0;
            int code = 0;
            for (int k = 0; k < 3; ++k) {
              const double raw = x[j][k] - x[i][k];
              const double nk = std::nearbyint(raw * inv_box[k]);
              const double dk = raw - box[k] * nk;
              d2 += dk * dk;
              code = 3 * code + 1 - static_cast<int>(nk);
            }
            if (d2 < rc2 && (!radii || d2 < reach2(i, (*radii)[j]))) emit(j, static_cast<std::uint8_t>(code));
          }
        }
  };
  // One pass per block into the block's own buffers (the search is the
  // expensive part, so it is done once), then the blocks are joined in order.
  start.assign(n + 1, 0);
  const std::size_t nb = block_count(n);
  std::vector<std::vector<std::int32_t>> block_nbr(nb);
  std::vector<std::vector<std::uint8_t>> block_image(nb);
  parallel_blocks(nb, threads, [&](std::size_t b) {
    const std::size_t lo = b * kPackingBlock, hi = std::min(n, lo + kPackingBlock);
    auto& bn = block_nbr[b];
    auto& bi = block_image[b];
    bn.reserve(16 * (hi - lo));
    bi.reserve(16 * (hi - lo));
    for (std::size_t i = lo; i < hi; ++i) {
      const std::size_t before = bn.size();
      visit(i, [&](std::int32_t j, std::uint8_t code) {
        bn.push_back(j);
        bi.push_back(code);
      });
      start[i + 1] = static_cast<std::int64_t>(bn.size() - before);
    }
  });
  std::partial_sum(start.begin(), start.end(), start.begin());
  nbr.resize(static_cast<std::size_t>(start[n]));
  image.resize(nbr.size());
  parallel_blocks(nb, threads, [&](std::size_t b) {
    const std::int64_t at = start[b * kPackingBlock];
    std::copy(block_nbr[b].begin(), block_nbr[b].end(), nbr.begin() + at);
    std::copy(block_image[b].begin(), block_image[b].end(), image.begin() + at);
  });
}

std::array<Eigen::Vector3d, 27> image_shifts(const Eigen::Vector3d& box) {
  std::array<Eigen::Vector3d, 27> s;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c)
        s[9 * a + 3 * b + c] = Eigen::Vector3d(a - 1, b - 1, c - 1).cwiseProduct(box);
  return s;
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
