#pragma once
/// The discretised model on one rank: particle nodes (6 DOFs each), the control
/// node of the macroscopic strains (6 DOFs), this rank's link elements with their
/// materials, and the node ownership ranges shared by all ranks.
#include <mpi.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "elements/link_element.hpp"
#include "materials/link_material.hpp"

namespace linkfem {

struct ModelStats {
  Index n_input_particles = 0;  ///< particles in the packing
  Index n_particles = 0;        ///< kept (load-carrying) particles
  Index n_rattlers = 0;         ///< removed as rattlers (0 or 1 link, repeatedly)
  Index n_links = 0;            ///< links kept
  Index n_links_removed = 0;    ///< links removed with the rattlers
  Index n_periodic_links = 0;   ///< links crossing the cell boundary
  Index n_two_link = 0;         ///< kept particles with 2 links (a free rotation each)
  double sum_link_length = 0;   ///< Σ L_c over kept links
  double packing_fraction = 0;  ///< of the input packing
};

struct MaterialSlot {
  int id = 0;
  std::string type;
  std::shared_ptr<const LinkMaterial> material;
};

struct ModelLink {
  std::unique_ptr<LinkElement> element;
  const LinkMaterial* material = nullptr;
  int material_id = 0;
  Index global_id = 0;  ///< index among all kept links (deterministic, rank independent)
};

struct Model {
  MPI_Comm comm = MPI_COMM_WORLD;
  Vec3 cell = Vec3::Zero();
  double volume = 0;
  Index n_particle_nodes = 0;
  Index control_node = 0;  ///< == n_particle_nodes: the last node
  Index pinned_node = 0;   ///< particle whose translations are fixed (removes rigid translation)
  Vec3 pinned_x = Vec3::Zero();  ///< position of the pinned node (on every rank)
  double first_radius = 1;       ///< radius of node 0 (on every rank): a length scale
  /// Node ownership: rank r owns nodes [node_begin[r], node_begin[r+1]); the
  /// control node belongs to the last rank.
  std::vector<Index> node_begin;
  /// The particle nodes this rank knows: its own (in node order), then the
  /// ghosts (the far ends of its links, ascending node numbers). Nothing here
  /// is of the size of the whole model.
  std::vector<Index> ghost_nodes;
  std::vector<Vec3> local_x;          ///< positions, owned then ghosts
  std::vector<Index> local_particle;  ///< input particle index, owned then ghosts
  std::vector<double> local_radius;
  std::vector<ModelLink> links;       ///< the links this rank assembles
  std::map<int, MaterialSlot> materials;
  ModelStats stats;

  Index n_nodes() const { return n_particle_nodes + 1; }
  int rank() const;
  Index owned_begin() const { return node_begin[rank()]; }
  Index owned_end() const { return node_begin[rank() + 1]; }
  /// Owned particle nodes: [owned_begin(), owned_particle_end()) (the control node excluded).
  Index owned_particle_end() const;
  /// Whether this rank holds the data of particle node n (owned or ghost).
  bool knows(Index n) const { return local_slot(n) >= 0; }
  /// Position, radius and input particle index of an owned or ghost particle
  /// node; std::out_of_range for a node this rank does not know.
  const Vec3& x(Index n) const { return local_x[checked_slot(n)]; }
  double radius(Index n) const { return local_radius[checked_slot(n)]; }
  Index particle(Index n) const { return local_particle[checked_slot(n)]; }

 private:
  Index local_slot(Index n) const;  ///< −1 when unknown
  Index checked_slot(Index n) const;
};

}  // namespace linkfem
