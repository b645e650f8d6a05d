#pragma once
/// Partitioning of the particle graph over ranks (particles = vertices, links =
/// edges weighted by the number of links between the pair): METIS k-way on one
/// rank, or PT-Scotch through PETSc's MatPartitioning on the distributed graph.
#include <mpi.h>

#include <utility>
#include <vector>

#include "elements/link_element.hpp"

namespace linkfem {

enum class PartitionMethod { Metis, Contiguous, PTScotch };

/// Part (0..nparts-1) of each of n vertices. Deterministic (fixed METIS seed), so
/// every rank computing it from the same graph gets the same answer.
std::vector<int> partition_graph(Index n, const std::vector<std::pair<Index, Index>>& edges, int nparts,
                                 PartitionMethod method);

/// A graph whose vertices are spread over the ranks in contiguous blocks, in
/// compressed rows: this rank's vertices are global [first, first + n), the
/// neighbours of its k-th vertex are adjncy[xadj[k] .. xadj[k+1]) (global ids,
/// no self loops) with weights.
struct DistributedGraph {
  Index n_global = 0;
  std::vector<Index> xadj{0};
  std::vector<Index> adjncy;
  std::vector<int> weights;
};

/// Compressed rows for vertices [first, first + n) from arcs (row, column),
/// rows in that range: self loops dropped, repeated arcs (several images of one
/// pair) merged into one edge whose weight is their number.
DistributedGraph weighted_adjacency(std::vector<std::pair<Index, Index>> arcs, Index first, Index n, Index n_global);

/// Collective over comm: the part (0..nparts-1) of each of this rank's
/// vertices, from PETSc's MatPartitioning with PT-Scotch (no rank holds the
/// whole graph). `-mat_partitioning_type` may choose another partitioner.
std::vector<int> partition_graph_distributed(const DistributedGraph& g, int nparts, MPI_Comm comm);

}  // namespace linkfem
