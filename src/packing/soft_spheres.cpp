#include "packing/soft_spheres.hpp"

#include <algorithm>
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
  list.build(x, box, 2 * rmax + skin, threads);
  x_at_build = x;
  ++builds;
}

void SoftSpheres::scale(double s) {
  box *= s;
  for (auto& xi : x) xi *= s;
  rebuild();
}

ForceSums compute_forces(SoftSpheres& s) {
  const std::size_t n = s.size();
  const std::size_t nb = block_count(n);
  std::vector<ForceSums> part(nb);
  const Eigen::Vector3d box = s.box;
  const Eigen::Vector3d inv_box = box.cwiseInverse();
  parallel_blocks(nb, s.threads, [&](std::size_t b) {
    ForceSums acc;
    const std::size_t lo = b * kPackingBlock, hi = std::min(n, lo + kPackingBlock);
    for (std::size_t i = lo; i < hi; ++i) {
      Eigen::Vector3d fi = Eigen::Vector3d::Zero();
      const Eigen::Vector3d xi = s.x[i];
      const double ri = s.r[i];
      for (std::int64_t m = s.list.start[i]; m < s.list.start[i + 1]; ++m) {
        const std::int32_t j = s.list.nbr[m];
        Eigen::Vector3d d = s.x[j] - xi;
        for (int k = 0; k < 3; ++k) d[k] -= box[k] * std::nearbyint(d[k] * inv_box[k]);
        const double sig = ri + s.r[j];
        const double d2 = d.squaredNorm();
        if (d2 >= sig * sig) continue;
        const double dist = std::sqrt(d2);
        const double delta = sig - dist;
        // Coincident centres have no direction; they are pushed apart by
        // their other neighbours (a random start makes this vanishingly rare).
        if (dist > 0) fi -= (delta / dist) * d;
        if (static_cast<std::size_t>(j) > i) {  // pair sums once
          acc.energy += 0.5 * delta * delta;
          acc.virial += delta * dist;
          acc.overlap_sum += delta;
          acc.overlap_max = std::max(acc.overlap_max, delta);
          ++acc.contacts;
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
