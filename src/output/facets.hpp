#pragma once
/// The contact facets of the links as drawable polygons (docs/model.md §1): each
/// link's facet is a regular polygon of area A centred at the link midpoint
/// x_i + Δ, in the plane normal to e_N (spanned by e_S1, e_S2). The same
/// polygons go to the VTK files and to results.h5 (read by the XDMF and by
/// scripts/plot_crack.py), so both show the same surfaces.
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "model/model.hpp"

namespace linkfem {

/// Vertices per facet polygon (a hexagon: round enough to read as a disc,
/// small enough for 10⁶ links).
inline constexpr int kFacetVertices = 6;

/// The facet vertices of a link, in order around e_N (right-handed).
std::array<Vec3, kFacetVertices> facet_polygon(const ModelLink& link, const Model& model);

/// The periodic image shift k of a link (zero for a link inside the cell).
Eigen::Vector3i link_shift(const ModelLink& link);

}  // namespace linkfem
