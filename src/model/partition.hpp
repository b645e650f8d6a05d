#pragma once
/// Partitioning of the particle graph over ranks (particles = vertices, links =
/// edges weighted by the number of links between the pair) with METIS k-way.
#include <utility>
#include <vector>

#include "elements/link_element.hpp"

namespace linkfem {

enum class PartitionMethod { Metis, Contiguous };

/// Part (0..nparts-1) of each of n vertices. Deterministic (fixed METIS seed), so
/// every rank computing it from the same graph gets the same answer.
std::vector<int> partition_graph(Index n, const std::vector<std::pair<Index, Index>>& edges, int nparts,
                                 PartitionMethod method);

}  // namespace linkfem
