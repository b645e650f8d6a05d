#include "packing/soft_spheres.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "packing/parallel.hpp"

namespace linkfem {

double SoftSpheres::packing_fraction() const {
  double vs = 0;
  for (double ri : r) vs += 4.0 / 3.0 * M_PI * ri * ri * ri;
  return vs / box.prod();
}

void SoftSpheres::rebuild() {
  const std::size_t n = size();
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      x[i][k] -= box[k] * std::floor(x[i][k] / box[k]);
      if (x[i][k] >= box[k]) x[i][k] = 0;  // −tiny wrapped to exactly box
    }
  const double rmax = *std::max_element(r.begin(), r.end());
  if (reorder_every > 0 && builds % reorder_every == 0) {
    const std::vector<std::int32_t> order = morton_order(x, box, 2 * rmax + skin);
    auto permute = [&](auto& a) {
      std::remove_reference_t<decltype(a)> b(a.size());
      for (std::size_t i = 0; i < n; ++i) b[i] = a[order[i]];
      a.swap(b);
    };
    permute(x);
    permute(r);
    if (v.size() == n) permute(v);
    if (f.size() == n) permute(f);
  }
  list.build(x, box, 2 * rmax + skin, threads);
  x_at_build = x;
  ++builds;
}

void SoftSpheres::scale(double s) {
  box *= s;
  for (auto& xi : x) xi *= s;
  rebuild();
}

namespace {
/// List entries handled together by the force loop (a particle has about 11).
constexpr int kChunk = 16;
}  // namespace

ForceSums compute_forces(SoftSpheres& s) {
  const std::size_t n = s.size();
  const std::size_t nb = block_count(n);
  std::vector<ForceSums> part(nb);
  const std::array<Eigen::Vector3d, 27> shift = image_shifts(s.box);
  parallel_blocks(nb, s.threads, [&](std::size_t b) {
    ForceSums acc;
    const std::size_t lo = b * kPackingBlock, hi = std::min(n, lo + kPackingBlock);
    for (std::size_t i = lo; i < hi; ++i) {
      Eigen::Vector3d fi = Eigen::Vector3d::Zero();
      const Eigen::Vector3d xi = s.x[i];
      const double ri = s.r[i];
      // The list is taken in chunks: first the differences, roots and
      // quotients of a whole chunk (loops without dependences between
      // entries, so the compiler evaluates several square roots at once),
      // then the sums in list order. It is branch-free: about half of the
      // entries overlap, in no predictable order, and pairs apart contribute
      // exact zeros, so the sums are those of the overlapping pairs alone.
      for (std::int64_t m0 = s.list.start[i]; m0 < s.list.start[i + 1]; m0 += kChunk) {
        const int len = static_cast<int>(std::min<std::int64_t>(kChunk, s.list.start[i + 1] - m0));
        alignas(64) double dx[kChunk], dy[kChunk], dz[kChunk], sig[kChunk];
        alignas(64) double dist[kChunk], delta[kChunk], c[kChunk];
        for (int k = 0; k < len; ++k) {
          const std::int32_t j = s.list.nbr[m0 + k];
          const Eigen::Vector3d& sh = shift[s.list.image[m0 + k]];
          dx[k] = s.x[j][0] + sh[0] - xi[0];
          dy[k] = s.x[j][1] + sh[1] - xi[1];
          dz[k] = s.x[j][2] + sh[2] - xi[2];
          sig[k] = ri + s.r[j];
        }
        for (int k = 0; k < len; ++k) {
          dist[k] = std::sqrt(dx[k] * dx[k] + dy[k] * dy[k] + dz[k] * dz[k]);
          delta[k] = std::max(sig[k] - dist[k], 0.0);
          // Coincident centres (d = 0) have no direction: the floor keeps c
          // finite, so c·d = 0 and their other neighbours push them apart
          // (a random start makes this vanishingly rare).
          c[k] = delta[k] / std::max(dist[k], 1e-300);
        }
        for (int k = 0; k < len; ++k) {
          fi[0] -= c[k] * dx[k];
          fi[1] -= c[k] * dy[k];
          fi[2] -= c[k] * dz[k];
          // Pair sums once, from the lower index.
          const double od = static_cast<std::size_t>(s.list.nbr[m0 + k]) > i ? delta[k] : 0.0;
          acc.energy += 0.5 * od * delta[k];
          acc.virial += od * dist[k];
          acc.overlap_sum += od;
          acc.overlap_max = std::max(acc.overlap_max, od);
          acc.contacts += od > 0;
        }
      }
      s.f[i] = fi;
      const double f2 = fi.squaredNorm(), fv = fi.dot(s.v[i]), v2 = s.v[i].squaredNorm();
      acc.f2 += f2;
      acc.fv += fv;
      acc.v2 += v2;
    }
    part[b] = acc;
  });
  ForceSums tot;
  for (const auto& p : part) {
    tot.energy += p.energy;
    tot.virial += p.virial;
    tot.f2 += p.f2;
    tot.fv += p.fv;
    tot.v2 += p.v2;
    tot.overlap_sum += p.overlap_sum;
    tot.overlap_max = std::max(tot.overlap_max, p.overlap_max);
    tot.contacts += p.contacts;
  }
  return tot;
}

}  // namespace linkfem
