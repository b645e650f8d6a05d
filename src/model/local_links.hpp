#pragma once
/// The links of one rank's own particles in the distributed set-up
/// (build_model): found among its particle copies, and numbered as the
/// whole-packing search would number them.
#include <optional>
#include <vector>

#include "model/link_search.hpp"
#include "model/model_input.hpp"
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
/// links (the deck's Link records) are all built on rank 0.
std::vector<FoundLink> find_local_links(const ModelInput& in, const SlabParticles& s);

/// Index of every kept link among all kept links, rank independent: in the
/// order (first end, second end, shift) of input indices, as the whole-packing
/// search lists them; explicit links (all on rank 0) keep the deck's order.
/// −1 for a link that is not `alive`. Collective.
std::vector<Index> global_link_ids(const ParticleDirectory& dir, Index n_copies, const std::vector<FoundLink>& links,
                                   const std::vector<char>& alive, bool in_deck_order, MPI_Comm comm);

}  // namespace linkfem
