#include "model/rattlers.hpp"

namespace linkfem {

RattlerReport remove_rattlers(Index n, std::vector<LinkEdge>& links) {
  RattlerReport rep;
  rep.active.assign(n, true);
  // Incidence lists; a link to the particle's own image counts twice.
  std::vector<Index> degree(n, 0), start(n + 1, 0), incident;
  for (const auto& l : links) { ++start[l.i + 1]; ++start[l.j + 1]; }
  for (Index a = 0; a < n; ++a) start[a + 1] += start[a];
  incident.resize(start[n]);
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (Index e = 0; e < static_cast<Index>(links.size()); ++e) {
      incident[fill[links[e].i]++] = e;
      incident[fill[links[e].j]++] = e;
    }
  }
  for (Index a = 0; a < n; ++a) degree[a] = start[a + 1] - start[a];
  std::vector<bool> link_alive(links.size(), true);
  std::vector<Index> queue;
  for (Index a = 0; a < n; ++a)
    if (degree[a] < 2) queue.push_back(a);
  while (!queue.empty()) {
    const Index a = queue.back();
    queue.pop_back();
    if (!rep.active[a]) continue;
    rep.active[a] = false;
    ++rep.n_removed;
    for (Index q = start[a]; q < start[a + 1]; ++q) {
      const Index e = incident[q];
      if (!link_alive[e]) continue;
      link_alive[e] = false;
      ++rep.n_links_removed;
      for (Index b : {links[e].i, links[e].j}) {
        if (b == a) continue;
        if (--degree[b] < 2 && rep.active[b]) queue.push_back(b);
      }
    }
  }
  std::vector<LinkEdge> kept;
  kept.reserve(links.size() - rep.n_links_removed);
  for (size_t e = 0; e < links.size(); ++e)
    if (link_alive[e]) kept.push_back(links[e]);
  links.swap(kept);
  for (Index a = 0; a < n; ++a)
    if (rep.active[a] && degree[a] == 2) ++rep.n_two_link;
  return rep;
}

DistributedRattlers remove_rattlers_distributed(const ParticleDirectory& dir, Index n_copies,
                                                const std::vector<std::pair<Index, Index>>& links, MPI_Comm comm) {
  DistributedRattlers out;
  out.entry_active.assign(size_t(dir.n_entries()), 1);
  out.link_alive.assign(links.size(), 1);
  std::vector<PetscInt> degree;
  for (;;) {
    std::vector<PetscInt> ends(size_t(n_copies), 0);  // a link to the particle's own image counts twice
    for (size_t e = 0; e < links.size(); ++e)
      if (out.link_alive[e]) { ++ends[links[e].first]; ++ends[links[e].second]; }
    degree = dir.sum_to_entries(ends);
    long dropped = 0;
    for (size_t a = 0; a < degree.size(); ++a)
      if (out.entry_active[a] && degree[a] < 2) { out.entry_active[a] = 0; ++dropped; }
    MPI_Allreduce(MPI_IN_PLACE, &dropped, 1, MPI_LONG, MPI_SUM, comm);
    if (dropped == 0) break;
    const std::vector<PetscInt> active = dir.entries_to_copies(out.entry_active);
    for (size_t e = 0; e < links.size(); ++e)
      if (out.link_alive[e] && !(active[links[e].first] && active[links[e].second])) out.link_alive[e] = 0;
  }
  long counts[3] = {0, 0, 0};  // removed particles, removed links, kept particles with 2 links
  for (size_t a = 0; a < degree.size(); ++a) {
    if (!out.entry_active[a]) ++counts[0];
    else if (degree[a] == 2) ++counts[2];
  }
  for (char alive : out.link_alive) counts[1] += alive ? 0 : 1;
  MPI_Allreduce(MPI_IN_PLACE, counts, 3, MPI_LONG, MPI_SUM, comm);
  out.n_removed = counts[0];
  out.n_links_removed = counts[1];
  out.n_two_link = counts[2];
  return out;
}

}  // namespace linkfem
