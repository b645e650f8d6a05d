#include "model/partition.hpp"

#include <metis.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace linkfem {

std::vector<int> partition_graph(Index n, const std::vector<std::pair<Index, Index>>& edges, int nparts,
                                 PartitionMethod method) {
  std::vector<int> part(n, 0);
  if (nparts <= 1 || n == 0) return part;
  if (method == PartitionMethod::Contiguous || n < 2 * nparts) {
    for (Index a = 0; a < n; ++a) part[a] = static_cast<int>(a * nparts / n);
    return part;
  }
  // CSR adjacency without self loops; parallel links (several images of one
  // pair) become one edge whose weight is their number.
  std::vector<std::pair<Index, Index>> adj;
  adj.reserve(2 * edges.size());
  for (const auto& [i, j] : edges)
    if (i != j) { adj.emplace_back(i, j); adj.emplace_back(j, i); }
  std::sort(adj.begin(), adj.end());
  std::vector<idx_t> xadj(n + 1, 0), adjncy, adjwgt;
  adjncy.reserve(adj.size());
  adjwgt.reserve(adj.size());
  for (size_t q = 0; q < adj.size(); ++q) {
    if (q > 0 && adj[q] == adj[q - 1]) { ++adjwgt.back(); continue; }
    adjncy.push_back(static_cast<idx_t>(adj[q].second));
    adjwgt.push_back(1);
    ++xadj[adj[q].first + 1];
  }
  for (Index a = 0; a < n; ++a) xadj[a + 1] += xadj[a];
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

}  // namespace linkfem
