#include "model/build_model.hpp"

#include <cmath>

#include <algorithm>
#include <cstdint>

#include "model/link_geometry_warnings.hpp"
#include "model/local_links.hpp"
#include "model/node_numbering.hpp"
#include "model/particle_directory.hpp"
#include "model/rattlers.hpp"
#include "model/slab_scatter.hpp"
#include "registry/element_registry.hpp"
#include "util/collective_error.hpp"
#include "util/record_exchange.hpp"

namespace linkfem {

double default_link_area(double ri, double rj) {
  const double r = std::min(ri, rj);
  return M_PI * r * r;
}

namespace {

struct NodeRecord {
  std::int64_t node, particle;
  double x[3], r;
};

struct LinkRecord {
  std::int64_t gid, node_i, node_j, particle_j;
  int shift[3], material;
  double branch[3], area, x_j[3], r_j;
  double facet[3];  ///< facet point − x_i (geometry power)
  int has_facet;
};

int owner_of(const std::vector<Index>& node_begin, Index node) {
  return int(std::upper_bound(node_begin.begin(), node_begin.end(), node) - node_begin.begin()) - 1;
}

}  // namespace

Model build_model(const ModelInput& in, MPI_Comm comm, PartitionMethod method) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const bool explicit_links = !in.links_rule;
  const bool power = in.links_rule && in.links_rule->geometry == "power";

  // 1. Rank 0 deals the particles out by slabs, each with the halo its links reach.
  double shared[3] = {0, 0, 0};  // largest radius, packing fraction, smallest radius
  if (rank == 0 && in.packing.size() > 0) {
    shared[0] = *std::max_element(in.packing.r.begin(), in.packing.r.end());
    shared[1] = in.packing.packing_fraction();
    shared[2] = *std::min_element(in.packing.r.begin(), in.packing.r.end());
  }
  MPI_Bcast(shared, 3, MPI_DOUBLE, 0, comm);
  warn_unequal_radii(shared[2], shared[0], comm, power);
  std::vector<PowerFace> faces;  // geometry power: this rank's faces, from rank 0
  double reach = 0;
  if (power) {
    std::vector<PowerFace> all;  // on rank 0, which holds the packing
    agree_on_input_errors(comm, [&] {
      if (rank == 0) all = power_diagram(in.packing).faces;
    });
    faces = deal_power_faces(all, in.packing, comm, reach);
  }
  const double halo = explicit_links ? 0.0
                      : power        ? reach * (1 + 1e-12)
                                     : 2.0 * in.links_rule->ratio * shared[0];  // L ≤ I_R (r_i + r_j)
  SlabParticles s = scatter_by_slab(in.packing, halo, explicit_links, comm);
  const Index n_copies = Index(s.id.size()), n_input = s.n_total;

  // 2. Each rank finds the links of its own particles, then rattlers go, collectively.
  std::vector<FoundLink> found;
  agree_on_input_errors(comm, [&] { found = find_local_links(in, s, faces); });
  faces = {};
  std::vector<std::pair<Index, Index>> ends;
  ends.reserve(found.size());
  for (const auto& f : found) ends.emplace_back(f.edge.i, f.edge.j);
  const ParticleDirectory dir(comm, s.n_total, s.id);
  const DistributedRattlers rat = remove_rattlers_distributed(dir, n_copies, ends, comm);
  ends = {};
  long n_found = long(found.size());
  MPI_Allreduce(MPI_IN_PLACE, &n_found, 1, MPI_LONG, MPI_SUM, comm);
  const long n_kept = n_found - long(rat.n_links_removed);
  if (n_kept == 0) {
    const std::string why = in.links_rule ? "at interaction ratio " + std::to_string(in.links_rule->ratio) : "";
    throw InputError(in.links_rule ? in.links_rule->loc : SourceLoc{in.deck_path, 0, 0},
                     "the packing has no load-carrying links " + why + " (" + std::to_string(n_found) +
                         " links before rattler removal): raise the interaction ratio or check the cell size");
  }
  const std::vector<Index> gid = global_link_ids(dir, n_copies, found, rat.link_alive, explicit_links, comm);

  // 3. Node numbers from the partition, told to every copy.
  Model m;
  m.comm = comm;
  m.cell = s.cell;
  m.volume = s.cell.prod();
  const std::vector<PetscInt> entry_node = number_nodes(dir, s, rat, found, method, comm, m.node_begin);
  const std::vector<PetscInt> copy_node = dir.entries_to_copies(entry_node);
  m.n_particle_nodes = m.node_begin[size];
  m.control_node = m.n_particle_nodes;
  m.pinned_node = 0;
  m.node_begin[size] = m.n_nodes();  // the control node lives on the last rank

  // 4. Particles move to the rank that owns their node, links to the owner of their first end.
  std::vector<std::vector<NodeRecord>> nodes_to(size);
  for (Index c = 0; c < n_copies; ++c)
    if (s.own[c] && copy_node[c] >= 0) {
      const Vec3& x = s.local.x[c];
      nodes_to[owner_of(m.node_begin, copy_node[c])].push_back({copy_node[c], s.id[c], {x.x(), x.y(), x.z()},
                                                               s.local.r[c]});
    }
  std::vector<std::vector<LinkRecord>> links_to(size);
  for (size_t e = 0; e < found.size(); ++e) {
    if (!rat.link_alive[e]) continue;
    const FoundLink& f = found[e];
    const Index ni = copy_node[f.edge.i], nj = copy_node[f.edge.j];
    const Vec3& xj = s.local.x[f.edge.j];
    links_to[owner_of(m.node_begin, ni)].push_back(
        {gid[e], ni, nj, s.id[f.edge.j], {f.edge.shift.x(), f.edge.shift.y(), f.edge.shift.z()}, f.material,
         {f.edge.branch.x(), f.edge.branch.y(), f.edge.branch.z()}, f.area, {xj.x(), xj.y(), xj.z()},
         s.local.r[f.edge.j], {0, 0, 0}, f.facet ? 1 : 0});
    if (f.facet)
      for (int k = 0; k < 3; ++k) links_to[owner_of(m.node_begin, ni)].back().facet[k] = (*f.facet)[k];
  }
  found = {};
  s = SlabParticles{};
  const std::vector<NodeRecord> my_nodes = exchange_records(nodes_to, comm);
  nodes_to = {};
  std::vector<LinkRecord> my_links = exchange_records(links_to, comm);
  links_to = {};
  std::sort(my_links.begin(), my_links.end(), [](const LinkRecord& a, const LinkRecord& b) { return a.gid < b.gid; });

  const Index begin = m.owned_begin(), end = m.owned_particle_end(), n_own = std::max<Index>(0, end - begin);
  m.local_x.resize(n_own);
  m.local_radius.resize(n_own);
  m.local_particle.resize(n_own);
  for (const NodeRecord& r : my_nodes) {
    const Index k = r.node - begin;
    m.local_x[k] = Vec3(r.x[0], r.x[1], r.x[2]);
    m.local_radius[k] = r.r;
    m.local_particle[k] = r.particle;
  }
  {  // ghosts: the far ends of this rank's links, ascending
    std::vector<const LinkRecord*> far;
    for (const LinkRecord& l : my_links)
      if (l.node_j < begin || l.node_j >= end) far.push_back(&l);
    std::sort(far.begin(), far.end(), [](const LinkRecord* a, const LinkRecord* b) { return a->node_j < b->node_j; });
    for (const LinkRecord* l : far) {
      if (!m.ghost_nodes.empty() && m.ghost_nodes.back() == l->node_j) continue;
      m.ghost_nodes.push_back(l->node_j);
      m.local_x.emplace_back(l->x_j[0], l->x_j[1], l->x_j[2]);
      m.local_radius.push_back(l->r_j);
      m.local_particle.push_back(l->particle_j);
    }
  }
  {  // node 0's position and radius, on every rank
    const int holder = owner_of(m.node_begin, m.pinned_node);
    double b[4] = {0, 0, 0, 1};
    if (rank == holder) b[0] = m.x(0).x(), b[1] = m.x(0).y(), b[2] = m.x(0).z(), b[3] = m.radius(0);
    MPI_Bcast(b, 4, MPI_DOUBLE, holder, comm);
    m.pinned_x = Vec3(b[0], b[1], b[2]);
    m.first_radius = b[3];
  }

  for (const auto& [id, mat] : in.materials) m.materials[id] = {id, mat.type, mat.material};
  auto& st = m.stats;
  st.n_input_particles = n_input;
  st.n_particles = m.n_particle_nodes;
  st.n_rattlers = rat.n_removed;
  st.n_links_removed = rat.n_links_removed;
  st.n_two_link = rat.n_two_link;
  st.n_links = n_kept;
  st.packing_fraction = shared[1];

  const auto& reg = ElementRegistry::instance();
  const std::string interior = in.links_rule ? in.links_rule->element : "ParticleLink";
  const std::string periodic = in.links_rule ? in.links_rule->periodic_element : "PeriodicLink";
  double sums[2] = {0, 0};  // Σ L over the kept links, links through the boundary
  LinkGeometryWatch watch;
  for (const LinkRecord& l : my_links) {
    watch.visit(m.local_radius[l.node_i - begin], l.r_j, Vec3(l.branch[0], l.branch[1], l.branch[2]).norm(),
                m.local_particle[l.node_i - begin], l.particle_j);
    LinkSpec spec;
    spec.i = l.node_i;
    spec.j = l.node_j;
    spec.branch = Vec3(l.branch[0], l.branch[1], l.branch[2]);
    spec.shift = Eigen::Vector3i(l.shift[0], l.shift[1], l.shift[2]);
    spec.area = l.area;
    if (l.has_facet) spec.facet = Vec3(l.facet[0], l.facet[1], l.facet[2]);
    spec.cell = m.cell;
    spec.control_node = m.control_node;
    const bool crosses = !spec.shift.isZero();
    sums[0] += spec.branch.norm();
    sums[1] += crosses ? 1 : 0;
    ModelLink ml;
    ml.element = reg.find(crosses ? periodic : interior)->make(spec);
    ml.material_id = l.material;
    ml.material = m.materials.at(l.material).material.get();
    ml.global_id = l.gid;
    m.links.push_back(std::move(ml));
  }
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, comm);
  st.sum_link_length = sums[0];
  st.n_periodic_links = Index(sums[1]);
  watch.warn_collectively(comm);
  return m;
}

}  // namespace linkfem
