#pragma once
/// Link generation (docs/model.md §1–2): every pair of particles, through every
/// periodic image, with centre distance L ≤ I_R (r_i + r_j) (= 2·I_R·R for equal
/// radii), each link once. Cell list: O(N).
#include <Eigen/Core>
#include <vector>

#include "elements/link_element.hpp"
#include "packing/packing.hpp"

namespace linkfem {

struct LinkEdge {
  Index i = 0, j = 0;        ///< particle indices, i ≤ j
  Eigen::Vector3i shift{0, 0, 0};  ///< image of j: x_j' = x_j + shift∘C (8)
  Vec3 branch{0, 0, 0};      ///< x_j' − x_i
  double length = 0;         ///< |branch|
};

/// All links of the whole packing for interaction ratio I_R ≥ 1. Throws
/// InputError if the interaction range reaches the cell size (2·I_R·r_max ≥ min C),
/// where one pair would be linked to its own image ambiguously.
/// The order is deterministic: by i, then j, then shift.
std::vector<LinkEdge> find_links_whole_packing(const Packing& p, double ratio);

}  // namespace linkfem
