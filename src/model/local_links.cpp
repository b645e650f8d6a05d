#include "model/local_links.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "model/build_model.hpp"
#include "model/power_diagram.hpp"
#include "util/error.hpp"
#include "util/record_exchange.hpp"
#include "util/rank_prefix.hpp"

namespace linkfem {

namespace {
struct FaceRecord {
  std::int64_t i, j;
  int shift[3];
  double branch[3], area, centroid[3];
};
}  // namespace

std::vector<PowerFace> deal_power_faces(const std::vector<PowerFace>& on_root, const Packing& packing_on_root,
                                        MPI_Comm comm, double& reach) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  std::vector<std::vector<FaceRecord>> to_rank(rank == 0 ? size : 0);
  reach = 0;
  if (rank == 0)
    for (const PowerFace& f : on_root) {
      reach = std::max(reach, f.branch.norm());
      to_rank[slab_of(packing_on_root.x[f.i].x(), packing_on_root.cell.x(), size)].push_back(
          {f.i, f.j, {f.shift[0], f.shift[1], f.shift[2]}, {f.branch[0], f.branch[1], f.branch[2]}, f.area,
           {f.centroid[0], f.centroid[1], f.centroid[2]}});
    }
  MPI_Bcast(&reach, 1, MPI_DOUBLE, 0, comm);
  std::vector<PowerFace> mine;
  for (const FaceRecord& r : exchange_records(to_rank, comm)) {
    PowerFace f;
    f.i = r.i, f.j = r.j, f.shift = Eigen::Vector3i(r.shift[0], r.shift[1], r.shift[2]);
    f.branch = Vec3(r.branch[0], r.branch[1], r.branch[2]);
    f.area = r.area;
    f.centroid = Vec3(r.centroid[0], r.centroid[1], r.centroid[2]);
    mine.push_back(f);
  }
  return mine;
}

std::vector<FoundLink> find_local_links(const ModelInput& in, const SlabParticles& s,
                                        const std::vector<PowerFace>& faces) {
  std::vector<FoundLink> out;
  const Packing& p = s.local;
  auto area = [&](const LinkEdge& e, const std::optional<double>& given) {
    return given ? *given : default_link_area(p.r[e.i], p.r[e.j]);
  };
  if (in.links_rule && in.links_rule->geometry == "power") {
    // Input indices to this rank's copies (s.id ascending); the halo holds
    // every second end, since it reaches the longest branch.
    auto copy_of = [&](std::int64_t id) {
      const auto it = std::lower_bound(s.id.begin(), s.id.end(), Index(id));
      if (it == s.id.end() || *it != id) throw std::logic_error("power link to a particle outside the halo");
      return Index(it - s.id.begin());
    };
    for (const PowerFace& f : faces) {
      LinkEdge e;
      e.i = copy_of(f.i), e.j = copy_of(f.j), e.shift = f.shift, e.branch = f.branch, e.length = f.branch.norm();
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
