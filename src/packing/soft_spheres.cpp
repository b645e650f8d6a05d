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
  const auto [rmin_it, rmax_it] = std::minmax_element(r.begin(), r.end());
  const double rmax = *rmax_it;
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
  // Unequal radii: each pair within r_i + r_j + skin (equal radii: the same
  // pairs as the one cutoff, found without the per-pair test).
  list.build(x, box, 2 * rmax + skin, threads, *rmin_it < rmax ? &r : nullptr, skin);
  x_at_build = x;
  ++builds;
}

void SoftSpheres::scale(double s) {
  box *= s;
  for (auto& xi : x) xi *= s;
  rebuild();
}

namespace {
/// The loop over a block of particles; with kPairSums also the sums over
/// pairs (energy, virial, overlaps, contacts), which cost about a third of
/// the loop and are only needed when FIRE tests for convergence.
///
/// A plain loop over each particle's list, one entry at a time: the
/// neighbours' positions are gathers either way, and chunked vector forms or a
/// half list with Newton's third law measured slower (bench/RESULTS.md,
/// "Packing generator").
template <bool kPairSums>
ForceSums block_forces(SoftSpheres& s, std::size_t lo, std::size_t hi) {
  double sx[27], sy[27], sz[27];
  {
    const std::array<Eigen::Vector3d, 27> shift = image_shifts(s.box);
    for (int k = 0; k < 27; ++k) sx[k] = shift[k][0], sy[k] = shift[k][1], sz[k] = shift[k][2];
  }
  const double* __restrict x = s.x[0].data();
  const double* __restrict r = s.r.data();
  const std::int64_t* __restrict start = s.list.start.data();
  const std::int32_t* __restrict nbr = s.list.nbr.data();
  const std::uint8_t* __restrict image = s.list.image.data();
  ForceSums acc;
  double energy = 0, virial = 0, overlap_sum = 0, overlap_max = 0;
  std::int64_t contacts = 0;
  for (std::size_t i = lo; i < hi; ++i) {
    double fx = 0, fy = 0, fz = 0;
    const double xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2], ri = r[i];
    // Branch-free: about half of the entries overlap, in no predictable
    // order, and pairs apart contribute exact zeros.
    for (std::int64_t m = start[i]; m < start[i + 1]; ++m) {
      const std::int32_t j = nbr[m];
      const int code = image[m];
      const double dx = x[3 * j] + sx[code] - xi, dy = x[3 * j + 1] + sy[code] - yi,
                   dz = x[3 * j + 2] + sz[code] - zi;
      const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double delta = std::max(ri + r[j] - dist, 0.0);
      // Coincident centres (d = 0) have no direction: the floor keeps c
      // finite, so c·d = 0 and their other neighbours push them apart
      // (a random start makes this vanishingly rare).
      const double c = delta / std::max(dist, 1e-300);
      fx -= c * dx;
      fy -= c * dy;
      fz -= c * dz;
      if constexpr (kPairSums) {
        const double od = static_cast<std::size_t>(j) > i ? delta : 0.0;  // each pair once, from the lower index
        energy += 0.5 * od * delta;
        virial += od * dist;
        overlap_sum += od;
        overlap_max = std::max(overlap_max, od);
        contacts += od > 0;
      }
    }
    const Eigen::Vector3d fi(fx, fy, fz);
    s.f[i] = fi;
    acc.f2 += fi.squaredNorm();
    acc.fv += fi.dot(s.v[i]);
    acc.v2 += s.v[i].squaredNorm();
  }
  acc.energy = energy;
  acc.virial = virial;
  acc.overlap_sum = overlap_sum;
  acc.overlap_max = overlap_max;
  acc.contacts = contacts;
  return acc;
}
}  // namespace

ForceSums compute_forces(SoftSpheres& s, bool pair_sums) {
  const std::size_t n = s.size();
  if (n == 0) return {};
  const std::size_t nb = block_count(n);
  std::vector<ForceSums> part(nb);
  parallel_blocks(nb, s.threads, [&](std::size_t b) {
    const std::size_t lo = b * kPackingBlock, hi = std::min(n, lo + kPackingBlock);
    part[b] = pair_sums ? block_forces<true>(s, lo, hi) : block_forces<false>(s, lo, hi);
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
