#pragma once
/// Node numbers of the kept particles in the distributed set-up (build_model):
/// the partition of the particle graph, then part by part, input order within
/// a part, so that each rank's DOFs are contiguous.
#include <vector>

#include "model/local_links.hpp"
#include "model/partition.hpp"
#include "model/rattlers.hpp"

namespace linkfem {

/// Collective: each directory entry's node number (−1 for a rattler); sets
/// node_begin (rank r gets nodes [node_begin[r], node_begin[r+1])). METIS and
/// Contiguous run on rank 0 from the gathered graph, PT-Scotch on the
/// distributed graph.
std::vector<PetscInt> number_nodes(const ParticleDirectory& dir, const SlabParticles& s, const DistributedRattlers& rat,
                                   const std::vector<FoundLink>& links, PartitionMethod method, MPI_Comm comm,
                                   std::vector<Index>& node_begin);

}  // namespace linkfem
