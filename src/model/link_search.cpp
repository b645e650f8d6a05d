#include "model/link_search.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "util/error.hpp"

namespace linkfem {

namespace {

/// Lexicographic sign of a shift: the self-image link (i, i, k) equals (i, i, −k).
bool positive_shift(const Eigen::Vector3i& k) {
  if (k.x() != 0) return k.x() > 0;
  if (k.y() != 0) return k.y() > 0;
  return k.z() > 0;
}

}  // namespace

std::vector<LinkEdge> find_links_whole_packing(const Packing& p, double ratio) {
  const Index n = static_cast<Index>(p.size());
  std::vector<LinkEdge> links;
  if (n == 0) return links;
  const double rmax = *std::max_element(p.r.begin(), p.r.end());
  const double cutoff = 2.0 * ratio * rmax;
  const double cmin = p.cell.minCoeff();
  if (cutoff >= cmin) {
    std::ostringstream m;
    m << "interaction range 2*I_R*R = " << cutoff << " reaches the cell size " << cmin
      << ": a particle would be linked to itself through several images; use a larger cell or a smaller "
         "interaction ratio";
    throw InputError(m.str());
  }
  // Cells of side ≥ cutoff: all partners lie in the 27 neighbouring cells. With
  // fewer than 3 cells along a side, different offsets reach the same cell
  // through different images (shifts), which is exactly the set of images in
  // range, each once.
  // At most ~2 cells per particle: a huge, sparse cell must not allocate a huge list.
  Eigen::Vector3i nc;
  double side = cutoff;
  for (;;) {
    for (int d = 0; d < 3; ++d)
      nc[d] = static_cast<int>(std::clamp(std::floor(p.cell[d] / side), 1.0, 1e6));
    if (double(nc.x()) * nc.y() * nc.z() <= std::max(27.0, 2.0 * double(n))) break;
    side *= 1.25;
  }
  const Index ncell = Index(nc.x()) * nc.y() * nc.z();
  std::vector<Index> head(ncell + 1, 0), order(n);
  std::vector<Eigen::Vector3i> cell_of(n);
  for (Index a = 0; a < n; ++a) {
    for (int d = 0; d < 3; ++d)
      cell_of[a][d] = std::clamp(static_cast<int>(p.x[a][d] / p.cell[d] * nc[d]), 0, nc[d] - 1);
  }
  auto flat = [&](const Eigen::Vector3i& c) { return (Index(c.z()) * nc.y() + c.y()) * nc.x() + c.x(); };
  for (Index a = 0; a < n; ++a) ++head[flat(cell_of[a]) + 1];
  for (Index c = 0; c < ncell; ++c) head[c + 1] += head[c];
  {
    std::vector<Index> fill(head.begin(), head.end() - 1);
    for (Index a = 0; a < n; ++a) order[fill[flat(cell_of[a])]++] = a;  // stable: ascending a per cell
  }
  for (Index i = 0; i < n; ++i) {
    const Eigen::Vector3i ci = cell_of[i];
    for (int oz = -1; oz <= 1; ++oz)
      for (int oy = -1; oy <= 1; ++oy)
        for (int ox = -1; ox <= 1; ++ox) {
          Eigen::Vector3i cj = ci + Eigen::Vector3i(ox, oy, oz), shift(0, 0, 0);
          for (int d = 0; d < 3; ++d) {
            if (cj[d] < 0) { cj[d] += nc[d]; shift[d] = -1; }
            if (cj[d] >= nc[d]) { cj[d] -= nc[d]; shift[d] = 1; }
          }
          const Index c = flat(cj);
          const Vec3 s = shift.cast<double>().cwiseProduct(p.cell);
          for (Index q = head[c]; q < head[c + 1]; ++q) {
            const Index j = order[q];
            if (j < i) continue;
            if (j == i && !positive_shift(shift)) continue;
            const Vec3 branch = p.x[j] + s - p.x[i];
            const double L = branch.norm();
            if (L <= ratio * (p.r[i] + p.r[j])) links.push_back({i, j, shift, branch, L});
          }
        }
  }
  std::sort(links.begin(), links.end(), [](const LinkEdge& a, const LinkEdge& b) {
    if (a.i != b.i) return a.i < b.i;
    if (a.j != b.j) return a.j < b.j;
    return std::lexicographical_compare(a.shift.data(), a.shift.data() + 3, b.shift.data(),
                                        b.shift.data() + 3);
  });
  return links;
}

}  // namespace linkfem
