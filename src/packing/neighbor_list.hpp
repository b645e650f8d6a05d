#pragma once
/// Verlet neighbour lists for spheres in a periodic box, built with a cell
/// list: O(N) time and memory per build.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace linkfem {

/// Full (both-way) neighbour lists in compressed rows: the neighbours of
/// particle i are nbr[start[i] .. start[i+1]). Every pair closer than
/// `cutoff` (centre distance, minimum image) at the time of the build is
/// listed, in a fixed order, so force sums are reproducible.
struct NeighborList {
  std::vector<std::int64_t> start;  ///< N + 1 row offsets
  std::vector<std::int32_t> nbr;    ///< neighbour indices
  /// Periodic image of each entry, as a code 0..26 of image_shifts(): at the
  /// build, x_j + shift − x_i is the minimum-image difference. It stays the
  /// right image until a particle has moved a quarter of the box, far beyond
  /// the skin that triggers a rebuild, so the force loop needs no rounding.
  std::vector<std::uint8_t> image;
  double cutoff = 0;                ///< build radius (length units of the positions)

  /// Build for positions `x` in the periodic box [0, box) (positions must be
  /// wrapped into the box). Requires cutoff < min(box)/2 so that the minimum
  /// image is the only image in range. `threads` only changes the speed.
  ///
  /// With `radii`, a pair is listed only within r_i + r_j + skin (cutoff must
  /// be at least 2 r_max + skin: it sizes the cells). With unequal sizes this
  /// keeps the small particles' lists short: at a size ratio 4 a cutoff of
  /// 2 r_max + skin would list ~8 times the pairs that can touch.
  void build(const std::vector<Eigen::Vector3d>& x, const Eigen::Vector3d& box, double cutoff,
             int threads, const std::vector<double>* radii = nullptr, double skin = 0);
};

/// The 27 image shifts (−1, 0, 1)·box per axis, indexed by the codes of
/// NeighborList::image: code = 9 (sx + 1) + 3 (sy + 1) + (sz + 1).
std::array<Eigen::Vector3d, 27> image_shifts(const Eigen::Vector3d& box);

/// Minimum-image difference x_j - x_i in a periodic box (any distance).
inline Eigen::Vector3d min_image(const Eigen::Vector3d& d, const Eigen::Vector3d& box) {
  return {d[0] - box[0] * std::nearbyint(d[0] / box[0]), d[1] - box[1] * std::nearbyint(d[1] / box[1]),
          d[2] - box[2] * std::nearbyint(d[2] / box[2])};
}

/// Permutation that orders particles along a Morton (Z-order) curve of cells
/// of side about `h`: neighbours in space become neighbours in memory, which
/// keeps large packings in cache.
std::vector<std::int32_t> morton_order(const std::vector<Eigen::Vector3d>& x,
                                       const Eigen::Vector3d& box, double h);

}  // namespace linkfem
