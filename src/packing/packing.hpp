#pragma once
/// A periodic packing of spheres: the cell and the particle centres and radii.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace linkfem {

struct Packing {
  Eigen::Vector3d cell = Eigen::Vector3d::Zero();  ///< cell sides Cx, Cy, Cz (periodic box [0, C))
  std::vector<Eigen::Vector3d> x;                  ///< centres, each in [0, C)
  std::vector<double> r;                           ///< radii

  size_t size() const { return x.size(); }
  double volume() const { return cell.prod(); }
  /// φ = Σ (4/3)π r³ / V (docs/model.md §3; for equal spheres 4πNR³/(3C³)).
  double packing_fraction() const;
};

}  // namespace linkfem
