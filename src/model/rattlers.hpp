#pragma once
/// Rattlers (docs/model.md §1): a particle with 0 or 1 link carries no load and is a
/// mechanism. They are removed with their links, repeatedly, since removing one
/// can leave a neighbour with a single link.
#include <utility>
#include <vector>

#include "model/link_search.hpp"
#include "model/particle_directory.hpp"

namespace linkfem {

struct RattlerReport {
  std::vector<bool> active;   ///< per particle: kept in the model
  Index n_removed = 0;        ///< particles removed
  Index n_links_removed = 0;  ///< links removed with them
  Index n_two_link = 0;       ///< kept particles with exactly 2 links (1 free rotation each)
};

/// Remove rattlers from `links` (in place) for a packing of n particles.
RattlerReport remove_rattlers(Index n, std::vector<LinkEdge>& links);

/// The same removal distributed: this rank holds links between its local
/// particle copies (the pairs index the copies of `dir`), each link on
/// exactly one rank. Rounds of "count every particle's links over all ranks,
/// drop those with fewer than 2" until none drops reach the same fixed point
/// as the serial queue (the largest sub-graph in which every particle has ≥ 2
/// links). Collective.
struct DistributedRattlers {
  std::vector<PetscInt> entry_active;  ///< per directory entry: 1 kept, 0 removed
  std::vector<char> link_alive;        ///< per local link
  Index n_removed = 0, n_links_removed = 0, n_two_link = 0;  ///< over all ranks
};
DistributedRattlers remove_rattlers_distributed(const ParticleDirectory& dir, Index n_copies,
                                                const std::vector<std::pair<Index, Index>>& links, MPI_Comm comm);

}  // namespace linkfem
