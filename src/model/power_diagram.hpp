#pragma once
/// The periodic power (radical, Laguerre) diagram of a packing, from Voro++'s
/// periodic polydisperse container (Rycroft 2009, Chaos 19, 041111): each
/// face shared by particle i and an image of particle j is a facet of the
/// `Links ... geometry power` model (docs/model.md §1 generalised, as in the
/// discrete mesoscale models whose facets come from a tessellation).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "packing/packing.hpp"

namespace linkfem {

struct PowerFace {
  std::int64_t i = 0, j = 0;           ///< particles, i ≤ j
  Eigen::Vector3i shift{0, 0, 0};      ///< image of j: x_j' = x_j + shift∘C
  Eigen::Vector3d branch{0, 0, 0};     ///< x_j' − x_i (the face is normal to it)
  double area = 0;                     ///< face area
  Eigen::Vector3d centroid{0, 0, 0};   ///< face centroid relative to x_i
};

struct PowerDiagram {
  std::vector<PowerFace> faces;  ///< each face once: i < j, or i == j with the shift > 0 lexicographically
  std::vector<double> volume;    ///< power cell volume of each particle (0: an empty cell)
};

/// The diagram of a periodic packing (centres in [0, C)). Deterministic: faces
/// in the order of i, then of the cell's faces. Throws InputError when a face
/// cannot be matched to an image of its neighbour (a cell narrower than the
/// particles' reach).
PowerDiagram power_diagram(const Packing& p);

}  // namespace linkfem
