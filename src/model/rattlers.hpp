#pragma once
/// Rattlers (MODEL.md §1): a particle with 0 or 1 link carries no load and is a
/// mechanism. They are removed with their links, repeatedly, since removing one
/// can leave a neighbour with a single link.
#include <vector>

#include "model/link_search.hpp"

namespace linkfem {

struct RattlerReport {
  std::vector<bool> active;   ///< per particle: kept in the model
  Index n_removed = 0;        ///< particles removed
  Index n_links_removed = 0;  ///< links removed with them
  Index n_two_link = 0;       ///< kept particles with exactly 2 links (1 free rotation each)
};

/// Remove rattlers from `links` (in place) for a packing of n particles.
RattlerReport remove_rattlers(Index n, std::vector<LinkEdge>& links);

}  // namespace linkfem
