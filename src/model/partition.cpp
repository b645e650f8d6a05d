#include "model/partition.hpp"

#include <metis.h>
#include <petscmat.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "fem/petsc_handles.hpp"

namespace linkfem {

std::vector<int> partition_graph(Index n, const std::vector<std::pair<Index, Index>>& edges, int nparts,
                                 PartitionMethod method) {
  std::vector<int> part(n, 0);
  if (nparts <= 1 || n == 0) return part;
  if (method == PartitionMethod::Contiguous || n < 2 * nparts) {
    for (Index a = 0; a < n; ++a) part[a] = static_cast<int>(a * nparts / n);
    return part;
  }
  std::vector<std::pair<Index, Index>> arcs;
  arcs.reserve(2 * edges.size());
  for (const auto& [i, j] : edges) {
    arcs.emplace_back(i, j);
    arcs.emplace_back(j, i);
  }
  const DistributedGraph g = weighted_adjacency(std::move(arcs), 0, n, n);
  std::vector<idx_t> xadj(g.xadj.begin(), g.xadj.end()), adjncy(g.adjncy.begin(), g.adjncy.end()),
      adjwgt(g.weights.begin(), g.weights.end());
  idx_t nv = static_cast<idx_t>(n), ncon = 1, np = nparts, objval = 0;
  std::vector<idx_t> p(n);
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 1;
  options[METIS_OPTION_NUMBERING] = 0;
  const int rc = METIS_PartGraphKway(&nv, &ncon, xadj.data(), adjncy.data(), nullptr, nullptr, adjwgt.data(), &np,
                                     nullptr, nullptr, options, &objval, p.data());
  if (rc != METIS_OK) throw std::runtime_error("METIS_PartGraphKway failed (code " + std::to_string(rc) + ")");
  for (Index a = 0; a < n; ++a) part[a] = static_cast<int>(p[a]);
  return part;
}

DistributedGraph weighted_adjacency(std::vector<std::pair<Index, Index>> arcs, Index first, Index n, Index n_global) {
  std::sort(arcs.begin(), arcs.end());
  DistributedGraph g;
  g.n_global = n_global;
  g.xadj.assign(size_t(n) + 1, 0);
  for (size_t q = 0; q < arcs.size(); ++q) {
    if (arcs[q].first == arcs[q].second) continue;
    if (q > 0 && arcs[q] == arcs[q - 1]) {
      ++g.weights.back();
      continue;
    }
    g.adjncy.push_back(arcs[q].second);
    g.weights.push_back(1);
    ++g.xadj[arcs[q].first - first + 1];
  }
  for (Index k = 0; k < n; ++k) g.xadj[k + 1] += g.xadj[k];
  return g;
}

std::vector<int> partition_graph_distributed(const DistributedGraph& g, int nparts, MPI_Comm comm) {
  const Index n = Index(g.xadj.size()) - 1;
  std::vector<int> part(size_t(n), 0);
  if (nparts <= 1) return part;
  // MatCreateMPIAdj takes the arrays over (PetscMalloc'd).
  PetscInt *ia = nullptr, *ja = nullptr, *w = nullptr;
  LF_PETSC(PetscMalloc1(n + 1, &ia));
  LF_PETSC(PetscMalloc1(g.adjncy.size(), &ja));
  LF_PETSC(PetscMalloc1(g.adjncy.size(), &w));
  for (Index k = 0; k <= n; ++k) ia[k] = PetscInt(g.xadj[k]);
  for (size_t q = 0; q < g.adjncy.size(); ++q) ja[q] = PetscInt(g.adjncy[q]), w[q] = PetscInt(g.weights[q]);
  PetscMat adj;
  LF_PETSC(MatCreateMPIAdj(comm, PetscInt(n), PetscInt(g.n_global), ia, ja, w, adj.out()));
  MatPartitioning mp;
  LF_PETSC(MatPartitioningCreate(comm, &mp));
  LF_PETSC(MatPartitioningSetAdjacency(mp, adj));
  LF_PETSC(MatPartitioningSetNParts(mp, nparts));
  LF_PETSC(MatPartitioningSetType(mp, MATPARTITIONINGPTSCOTCH));
  LF_PETSC(MatPartitioningSetFromOptions(mp));
  IS is;
  LF_PETSC(MatPartitioningApply(mp, &is));
  const PetscInt* p = nullptr;
  LF_PETSC(ISGetIndices(is, &p));
  for (Index k = 0; k < n; ++k) part[k] = int(p[k]);
  LF_PETSC(ISRestoreIndices(is, &p));
  LF_PETSC(ISDestroy(&is));
  LF_PETSC(MatPartitioningDestroy(&mp));
  return part;
}

}  // namespace linkfem
