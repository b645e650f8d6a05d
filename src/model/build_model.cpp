#include "model/build_model.hpp"

#include <cmath>

#include <algorithm>

#include "model/link_search.hpp"
#include "model/rattlers.hpp"
#include "registry/element_registry.hpp"

namespace linkfem {

double default_link_area(double ri, double rj) {
  const double r = std::min(ri, rj);
  return M_PI * r * r;
}

namespace {

struct GraphLink {
  LinkEdge edge;
  int material;
  std::optional<double> area;
};

std::vector<GraphLink> links_of(const ModelInput& in) {
  std::vector<GraphLink> out;
  if (in.links_rule) {
    for (auto& e : find_links_whole_packing(in.packing, in.links_rule->ratio))
      out.push_back({e, in.links_rule->material, in.links_rule->area});
    return out;
  }
  const auto& p = in.packing;
  for (const auto& l : in.explicit_links) {
    LinkEdge e;
    e.i = l.i;
    e.j = l.j;
    e.shift = l.image;
    e.branch = p.x[l.j] + l.image.cast<double>().cwiseProduct(p.cell) - p.x[l.i];
    e.length = e.branch.norm();
    if (!(e.length > 0))
      throw InputError(l.loc, "Link " + std::to_string(l.id) + " has zero length (coincident particles)");
    out.push_back({e, l.material, l.area});
  }
  return out;
}

}  // namespace

Model build_model(const ModelInput& in, MPI_Comm comm, PartitionMethod method) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const Packing& p = in.packing;
  const Index n_in = static_cast<Index>(p.size());

  std::vector<GraphLink> graph = links_of(in);
  std::vector<LinkEdge> edges;
  edges.reserve(graph.size());
  for (const auto& g : graph) edges.push_back(g.edge);
  const size_t n_found = edges.size();
  const RattlerReport rattlers = remove_rattlers(n_in, edges);
  {  // keep the links whose both ends survived, with their material and area
    std::vector<GraphLink> g2;
    g2.reserve(edges.size());
    for (const auto& g : graph)
      if (rattlers.active[g.edge.i] && rattlers.active[g.edge.j]) g2.push_back(g);
    graph.swap(g2);
  }
  if (graph.empty()) {
    const std::string why = in.links_rule ? "at interaction ratio " + std::to_string(in.links_rule->ratio) : "";
    throw InputError(in.links_rule ? in.links_rule->loc : SourceLoc{in.deck_path, 0, 0},
                     "the packing has no load-carrying links " + why + " (" + std::to_string(n_found) +
                         " links before rattler removal): raise the interaction ratio or check the cell size");
  }

  Model m;
  m.comm = comm;
  m.cell = p.cell;
  m.volume = p.volume();
  // Nodes: the kept particles, numbered so that each rank's are contiguous
  // (part by part, input order within a part).
  std::vector<Index> kept_particles;
  for (Index a = 0; a < n_in; ++a)
    if (rattlers.active[a]) kept_particles.push_back(a);
  const Index n_nodes = static_cast<Index>(kept_particles.size());
  std::vector<Index> compact(n_in, -1);
  for (Index c = 0; c < n_nodes; ++c) compact[kept_particles[c]] = c;
  std::vector<std::pair<Index, Index>> pairs;
  pairs.reserve(graph.size());
  for (const auto& g : graph) pairs.emplace_back(compact[g.edge.i], compact[g.edge.j]);
  const std::vector<int> part = partition_graph(n_nodes, pairs, size, method);
  std::vector<Index> order(n_nodes);
  for (Index c = 0; c < n_nodes; ++c) order[c] = c;
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return part[a] < part[b]; });
  std::vector<Index> node_of(n_in, -1);
  m.node_begin.assign(size + 1, 0);
  for (Index k = 0; k < n_nodes; ++k) {
    const Index a = kept_particles[order[k]];
    node_of[a] = k;
    m.node_x.push_back(p.x[a]);
    m.node_radius.push_back(p.r[a]);
    m.node_particle.push_back(a);
    ++m.node_begin[part[order[k]] + 1];
  }
  for (int r = 0; r < size; ++r) m.node_begin[r + 1] += m.node_begin[r];
  m.n_particle_nodes = n_nodes;
  m.control_node = m.n_particle_nodes;
  m.pinned_node = 0;
  m.node_begin[size] = m.n_nodes();  // the control node lives on the last rank

  for (const auto& [id, mat] : in.materials) m.materials[id] = {id, mat.type, mat.material};

  auto& st = m.stats;
  st.n_input_particles = n_in;
  st.n_particles = m.n_particle_nodes;
  st.n_rattlers = rattlers.n_removed;
  st.n_links_removed = rattlers.n_links_removed;
  st.n_two_link = rattlers.n_two_link;
  st.n_links = static_cast<Index>(graph.size());
  st.packing_fraction = p.packing_fraction();

  const Index begin = m.node_begin[rank], end = m.node_begin[rank + 1];
  const auto& reg = ElementRegistry::instance();
  const std::string interior = in.links_rule ? in.links_rule->element : "ParticleLink";
  const std::string periodic = in.links_rule ? in.links_rule->periodic_element : "PeriodicLink";
  for (Index gid = 0; gid < static_cast<Index>(graph.size()); ++gid) {
    const auto& g = graph[gid];
    const LinkEdge& e = g.edge;
    st.sum_link_length += e.length;
    const bool crosses = !e.shift.isZero();
    if (crosses) ++st.n_periodic_links;
    const Index ni = node_of[e.i], nj = node_of[e.j];
    if (ni < begin || ni >= end) continue;  // the owner of the first end assembles the link
    LinkSpec s;
    s.i = ni;
    s.j = nj;
    s.branch = e.branch;
    s.shift = e.shift;
    s.area = g.area ? *g.area : default_link_area(p.r[e.i], p.r[e.j]);
    s.cell = p.cell;
    s.control_node = m.control_node;
    ModelLink ml;
    ml.element = reg.find(crosses ? periodic : interior)->make(s);
    ml.material_id = g.material;
    ml.material = m.materials.at(g.material).material.get();
    ml.global_id = gid;
    m.links.push_back(std::move(ml));
  }
  return m;
}

}  // namespace linkfem
