#include "model/local_links.hpp"

#include <algorithm>

#include "model/build_model.hpp"
#include "model/power_diagram.hpp"
#include "util/error.hpp"
#include "util/rank_prefix.hpp"

namespace linkfem {

std::vector<FoundLink> find_local_links(const ModelInput& in, const SlabParticles& s) {
  std::vector<FoundLink> out;
  const Packing& p = s.local;
  auto area = [&](const LinkEdge& e, const std::optional<double>& given) {
    return given ? *given : default_link_area(p.r[e.i], p.r[e.j]);
  };
  if (in.links_rule && in.links_rule->geometry == "power") {
    // One rank holds the whole packing (build_model refuses more).
    for (const PowerFace& f : power_diagram(p).faces) {
      LinkEdge e;
      e.i = f.i, e.j = f.j, e.shift = f.shift, e.branch = f.branch, e.length = f.branch.norm();
      out.push_back({e, in.links_rule->material, f.area, f.centroid});
    }
    return out;
  }
  if (in.links_rule) {
    for (const auto& e : find_links_whole_packing(p, in.links_rule->ratio))
      if (s.own[e.i]) out.push_back({e, in.links_rule->material, area(e, in.links_rule->area)});
    return out;
  }
  if (s.id.empty()) return out;  // explicit links: every particle is on rank 0 (its copy k is particle k)
  for (const auto& l : in.explicit_links) {
    LinkEdge e;
    e.i = l.i;
    e.j = l.j;
    e.shift = l.image;
    e.branch = p.x[l.j] + l.image.cast<double>().cwiseProduct(p.cell) - p.x[l.i];
    e.length = e.branch.norm();
    if (!(e.length > 0))
      throw InputError(l.loc, "Link " + std::to_string(l.id) + " has zero length (coincident particles)");
    out.push_back({e, l.material, area(e, l.area)});
  }
  return out;
}

std::vector<Index> global_link_ids(const ParticleDirectory& dir, Index n_copies, const std::vector<FoundLink>& links,
                                   const std::vector<char>& alive, bool in_deck_order, MPI_Comm comm) {
  std::vector<Index> gid(links.size(), -1);
  if (in_deck_order) {
    Index next = 0;
    for (size_t e = 0; e < links.size(); ++e)
      if (alive[e]) gid[e] = next++;
    return gid;
  }
  std::vector<PetscInt> count(size_t(n_copies), 0);
  for (size_t e = 0; e < links.size(); ++e)
    if (alive[e]) ++count[links[e].edge.i];
  // Per directory entry: its links' count, then the number of links before it.
  std::vector<PetscInt> first = dir.sum_to_entries(count);
  long here = 0;
  for (PetscInt& c : first) {
    const PetscInt k = c;
    c = PetscInt(here);
    here += k;
  }
  const long before = sum_over_lower_ranks(here, comm);
  for (PetscInt& c : first) c += PetscInt(before);
  std::vector<PetscInt> next = dir.entries_to_copies(first);
  for (size_t e = 0; e < links.size(); ++e)  // a rank's links of one first end are consecutive, in order
    if (alive[e]) gid[e] = next[links[e].edge.i]++;
  return gid;
}

}  // namespace linkfem
