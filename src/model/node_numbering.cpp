#include "model/node_numbering.hpp"

#include <algorithm>
#include <cstdint>

#include "util/rank_prefix.hpp"
#include "util/record_exchange.hpp"

namespace linkfem {

namespace {

/// The partition, on rank 0 from the gathered graph of kept particles and links
/// (METIS is serial): node numbers part by part, input order within a part.
/// Returns each directory entry's node (−1 for a rattler) and sets node_begin.
std::vector<PetscInt> number_nodes_on_root(const ParticleDirectory& dir, const SlabParticles& s,
                                   const DistributedRattlers& rat, const std::vector<FoundLink>& links,
                                   PartitionMethod method, MPI_Comm comm, std::vector<Index>& node_begin) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  struct Pair {
    std::int64_t a, b;
  };
  std::vector<std::vector<std::int64_t>> kept_to_root(1);
  for (Index a = 0; a < dir.n_entries(); ++a)
    if (rat.entry_active[a]) kept_to_root[0].push_back(dir.first_entry() + a);
  std::vector<std::vector<Pair>> pairs_to_root(1);
  for (size_t e = 0; e < links.size(); ++e)
    if (rat.link_alive[e]) pairs_to_root[0].push_back({s.id[links[e].edge.i], s.id[links[e].edge.j]});
  const std::vector<std::int64_t> kept = exchange_records(kept_to_root, comm);  // ascending on rank 0
  kept_to_root.clear();
  const std::vector<Pair> pairs = exchange_records(pairs_to_root, comm);
  pairs_to_root.clear();

  std::vector<std::vector<PetscInt>> node_to_rank;
  node_begin.assign(size + 1, 0);
  if (rank == 0) {
    const Index n = Index(kept.size());
    std::vector<PetscInt> node_of(size_t(s.n_total), -1);  // compact index first, node number after
    for (Index c = 0; c < n; ++c) node_of[kept[c]] = PetscInt(c);
    std::vector<std::pair<Index, Index>> graph;
    graph.reserve(pairs.size());
    for (const Pair& p : pairs) graph.emplace_back(node_of[p.a], node_of[p.b]);
    const std::vector<int> part = partition_graph(n, graph, size, method);
    graph = {};
    std::vector<Index> order(n);
    for (Index c = 0; c < n; ++c) order[c] = c;
    std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return part[a] < part[b]; });
    for (Index k = 0; k < n; ++k) {
      node_of[kept[order[k]]] = PetscInt(k);
      ++node_begin[part[order[k]] + 1];
    }
    for (int r = 0; r < size; ++r) node_begin[r + 1] += node_begin[r];
    node_to_rank.resize(size);
    for (int r = 0; r < size; ++r)
      node_to_rank[r].assign(node_of.begin() + dir.first_entry_of(r), node_of.begin() + dir.first_entry_of(r + 1));
  }
  static_assert(sizeof(Index) == sizeof(std::int64_t));
  MPI_Bcast(node_begin.data(), size + 1, MPI_INT64_T, 0, comm);
  return exchange_records(node_to_rank, comm);
}

/// The same numbering from a partition of the distributed graph: the kept
/// particles are numbered in input order (each rank's a contiguous block), each
/// rank's directory entries get their links' other ends from the ranks that
/// hold the links, and PT-Scotch partitions without any rank seeing the graph.
std::vector<PetscInt> number_nodes_distributed(const ParticleDirectory& dir, const SlabParticles& s,
                                               const DistributedRattlers& rat, const std::vector<FoundLink>& links,
                                               MPI_Comm comm, std::vector<Index>& node_begin) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  // Compact numbers of the kept particles, told to every copy.
  long n_kept = 0, n_total = 0;
  for (PetscInt a : rat.entry_active) n_kept += a ? 1 : 0;
  const long first = sum_over_lower_ranks(n_kept, comm);
  MPI_Allreduce(&n_kept, &n_total, 1, MPI_LONG, MPI_SUM, comm);
  std::vector<PetscInt> entry_compact(rat.entry_active.size(), -1);
  {
    long next = first;
    for (size_t a = 0; a < entry_compact.size(); ++a)
      if (rat.entry_active[a]) entry_compact[a] = PetscInt(next++);
  }
  const std::vector<PetscInt> copy_compact = dir.entries_to_copies(entry_compact);
  // Both directions of every link to the holders of its ends' entries.
  struct Edge {
    std::int64_t row, col;
  };
  std::vector<std::vector<Edge>> edges_to(size);
  for (size_t e = 0; e < links.size(); ++e) {
    if (!rat.link_alive[e]) continue;
    const Index i = links[e].edge.i, j = links[e].edge.j;
    edges_to[dir.owner_of(s.id[i])].push_back({copy_compact[i], copy_compact[j]});
    edges_to[dir.owner_of(s.id[j])].push_back({copy_compact[j], copy_compact[i]});
  }
  std::vector<std::pair<Index, Index>> arcs;
  for (const Edge& e : exchange_records(edges_to, comm)) arcs.emplace_back(e.row, e.col);
  edges_to = {};
  const std::vector<int> part =
      partition_graph_distributed(weighted_adjacency(std::move(arcs), first, n_kept, n_total), size, comm);
  // Node numbers: part by part, input order within a part.
  std::vector<long> in_part(size, 0), total(size, 0);
  for (int q : part) ++in_part[q];
  std::vector<long> before = sum_over_lower_ranks(in_part, comm);
  MPI_Allreduce(in_part.data(), total.data(), size, MPI_LONG, MPI_SUM, comm);
  node_begin.assign(size + 1, 0);
  for (int r = 0; r < size; ++r) node_begin[r + 1] = node_begin[r] + total[r];
  std::vector<PetscInt> entry_node(rat.entry_active.size(), -1);
  for (size_t a = 0, k = 0; a < entry_node.size(); ++a)
    if (rat.entry_active[a]) {
      const int q = part[k++];
      entry_node[a] = PetscInt(node_begin[q] + before[q]++);
    }
  return entry_node;
}

}  // namespace

std::vector<PetscInt> number_nodes(const ParticleDirectory& dir, const SlabParticles& s, const DistributedRattlers& rat,
                                   const std::vector<FoundLink>& links, PartitionMethod method, MPI_Comm comm,
                                   std::vector<Index>& node_begin) {
  return method == PartitionMethod::PTScotch ? number_nodes_distributed(dir, s, rat, links, comm, node_begin)
                                             : number_nodes_on_root(dir, s, rat, links, method, comm, node_begin);
}

}  // namespace linkfem
