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

}  // namespace linkfem
