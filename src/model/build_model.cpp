#include "model/build_model.hpp"

#include <cmath>

#include <algorithm>
#include <cstdint>

#include "model/link_search.hpp"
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

/// A link found on a rank, between two of its particle copies.
struct FoundLink {
  LinkEdge edge;  ///< i, j: indices of the copies
  int material = 0;
  double area = 0;
};

/// The links of this rank's own particles (the first end is in its slab), in
/// the order (first end, second end, shift) of the input indices.
std::vector<FoundLink> find_local_links(const ModelInput& in, const SlabParticles& s) {
  std::vector<FoundLink> out;
  const Packing& p = s.local;
  auto area = [&](const LinkEdge& e, const std::optional<double>& given) {
    return given ? *given : default_link_area(p.r[e.i], p.r[e.j]);
  };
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

/// Index of every kept link among all kept links, rank independent: in the
/// order (first end, second end, shift) of input indices, as the whole-packing
/// search lists them. Explicit links (all on rank 0) keep the deck's order.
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
  long here = 0, before = 0;
  for (PetscInt& c : first) {
    const PetscInt k = c;
    c = PetscInt(here);
    here += k;
  }
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  MPI_Exscan(&here, &before, 1, MPI_LONG, MPI_SUM, comm);
  if (rank == 0) before = 0;  // MPI_Exscan leaves rank 0's result undefined
  for (PetscInt& c : first) c += PetscInt(before);
  std::vector<PetscInt> next = dir.entries_to_copies(first);
  for (size_t e = 0; e < links.size(); ++e)  // a rank's links of one first end are consecutive, in order
    if (alive[e]) gid[e] = next[links[e].edge.i]++;
  return gid;
}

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
  struct Block {
    std::int64_t first, n;
  };
  std::vector<std::vector<std::int64_t>> kept_to_root(1);
  for (Index a = 0; a < dir.n_entries(); ++a)
    if (rat.entry_active[a]) kept_to_root[0].push_back(dir.first_entry() + a);
  std::vector<std::vector<Pair>> pairs_to_root(1);
  for (size_t e = 0; e < links.size(); ++e)
    if (rat.link_alive[e]) pairs_to_root[0].push_back({s.id[links[e].edge.i], s.id[links[e].edge.j]});
  std::vector<std::vector<Block>> block_to_root(1, {Block{dir.first_entry(), dir.n_entries()}});
  const std::vector<std::int64_t> kept = exchange_records(kept_to_root, comm);  // ascending on rank 0
  kept_to_root.clear();
  const std::vector<Pair> pairs = exchange_records(pairs_to_root, comm);
  pairs_to_root.clear();
  const std::vector<Block> blocks = exchange_records(block_to_root, comm);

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
      node_to_rank[r].assign(node_of.begin() + blocks[r].first, node_of.begin() + blocks[r].first + blocks[r].n);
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
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  // Compact numbers of the kept particles, told to every copy.
  long n_kept = 0, first = 0, n_total = 0;
  for (PetscInt a : rat.entry_active) n_kept += a ? 1 : 0;
  MPI_Exscan(&n_kept, &first, 1, MPI_LONG, MPI_SUM, comm);
  MPI_Allreduce(&n_kept, &n_total, 1, MPI_LONG, MPI_SUM, comm);
  if (rank == 0) first = 0;  // MPI_Exscan leaves rank 0's result undefined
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
    if (copy_compact[i] == copy_compact[j]) continue;  // a link to the particle's own image
    edges_to[dir.owner_of(s.id[i])].push_back({copy_compact[i], copy_compact[j]});
    edges_to[dir.owner_of(s.id[j])].push_back({copy_compact[j], copy_compact[i]});
  }
  std::vector<Edge> mine = exchange_records(edges_to, comm);
  edges_to = {};
  std::sort(mine.begin(), mine.end(), [](const Edge& a, const Edge& b) {
    return a.row != b.row ? a.row < b.row : a.col < b.col;
  });
  DistributedGraph g;
  g.n_global = n_total;
  g.xadj.assign(size_t(n_kept) + 1, 0);
  for (size_t q = 0; q < mine.size(); ++q) {
    if (q > 0 && mine[q].row == mine[q - 1].row && mine[q].col == mine[q - 1].col) {
      ++g.weights.back();  // several images of one pair: one edge, weighted
      continue;
    }
    g.adjncy.push_back(mine[q].col);
    g.weights.push_back(1);
    ++g.xadj[mine[q].row - first + 1];
  }
  mine = {};
  for (long k = 0; k < n_kept; ++k) g.xadj[k + 1] += g.xadj[k];
  const std::vector<int> part = partition_graph_distributed(g, size, comm);
  // Node numbers: part by part, input order within a part.
  std::vector<long> in_part(size, 0), before(size, 0), total(size, 0);
  for (int q : part) ++in_part[q];
  MPI_Exscan(in_part.data(), before.data(), size, MPI_LONG, MPI_SUM, comm);
  if (rank == 0) std::fill(before.begin(), before.end(), 0);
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

struct NodeRecord {
  std::int64_t node, particle;
  double x[3], r;
};

struct LinkRecord {
  std::int64_t gid, node_i, node_j, particle_j;
  int shift[3], material;
  double branch[3], area, x_j[3], r_j;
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

  // 1. Rank 0 deals the particles out by slabs, each with the halo its links reach.
  double shared[2] = {0, 0};  // largest radius, packing fraction
  if (rank == 0 && in.packing.size() > 0) {
    shared[0] = *std::max_element(in.packing.r.begin(), in.packing.r.end());
    shared[1] = in.packing.packing_fraction();
  }
  MPI_Bcast(shared, 2, MPI_DOUBLE, 0, comm);
  const double halo = explicit_links ? 0.0 : 2.0 * in.links_rule->ratio * shared[0];  // L ≤ I_R (r_i + r_j)
  SlabParticles s = scatter_by_slab(in.packing, halo, explicit_links, comm);
  const Index n_copies = Index(s.id.size()), n_input = s.n_total;

  // 2. Each rank finds the links of its own particles, then rattlers go, collectively.
  std::vector<FoundLink> found;
  agree_on_input_errors(comm, [&] { found = find_local_links(in, s); });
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
  const std::vector<PetscInt> entry_node =
      method == PartitionMethod::PTScotch ? number_nodes_distributed(dir, s, rat, found, comm, m.node_begin)
                                          : number_nodes_on_root(dir, s, rat, found, method, comm, m.node_begin);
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
         s.local.r[f.edge.j]});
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
  for (const LinkRecord& l : my_links) {
    LinkSpec spec;
    spec.i = l.node_i;
    spec.j = l.node_j;
    spec.branch = Vec3(l.branch[0], l.branch[1], l.branch[2]);
    spec.shift = Eigen::Vector3i(l.shift[0], l.shift[1], l.shift[2]);
    spec.area = l.area;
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
  return m;
}

}  // namespace linkfem
