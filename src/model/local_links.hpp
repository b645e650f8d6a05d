#pragma once
/// The links of one rank's own particles in the distributed set-up
/// (build_model): found among its particle copies, and numbered as the
/// whole-packing search would number them.
#include <optional>
#include <vector>

#include "model/link_search.hpp"
#include "model/model_input.hpp"
#include "model/power_diagram.hpp"
#include "model/particle_directory.hpp"
#include "model/slab_scatter.hpp"

namespace linkfem {

/// A link found on a rank, between two of its particle copies.
struct FoundLink {
  LinkEdge edge;  ///< i, j: indices of the copies
  int material = 0;
  double area = 0;
  std::optional<Vec3> facet;  ///< facet point − x_i (geometry power); none: the midpoint
};

/// The links of this rank's own particles (the first end is in its slab), in
/// the order (first end, second end, shift) of the input indices. Explicit
/// links (the deck's Link records) are all built on rank 0. With geometry
/// power the links are `faces` (this rank's share of the power diagram, in
/// input indices; see deal_power_faces).
std::vector<FoundLink> find_local_links(const ModelInput& in, const SlabParticles& s,
                                        const std::vector<PowerFace>& faces = {});

/// Geometry power: rank 0 sends each face of the whole packing's diagram
/// (`on_root`, read there only) to the rank whose slab holds its first
/// particle, in the order of the diagram, so link numbers do not depend on
/// the ranks. `reach` receives the longest branch on every rank (the halo the
/// slabs need). Collective.
std::vector<PowerFace> deal_power_faces(const std::vector<PowerFace>& on_root, const Packing& packing_on_root,
                                        MPI_Comm comm, double& reach);

/// Index of every kept link among all kept links, rank independent: in the
/// order (first end, second end, shift) of input indices, as the whole-packing
/// search lists them; explicit links (all on rank 0) keep the deck's order.
/// −1 for a link that is not `alive`. Collective.
std::vector<Index> global_link_ids(const ParticleDirectory& dir, Index n_copies, const std::vector<FoundLink>& links,
                                   const std::vector<char>& alive, bool in_deck_order, MPI_Comm comm);

}  // namespace linkfem
