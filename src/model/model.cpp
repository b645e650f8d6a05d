#include "model/model.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace linkfem {

int Model::rank() const {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

Index Model::owned_particle_end() const { return std::min(owned_end(), n_particle_nodes); }

Index Model::local_slot(Index n) const {
  if (node_begin.empty()) return -1;
  const Index b = owned_begin(), e = owned_particle_end();
  if (n >= b && n < e) return n - b;
  const auto it = std::lower_bound(ghost_nodes.begin(), ghost_nodes.end(), n);
  if (it == ghost_nodes.end() || *it != n) return -1;
  return (e > b ? e - b : 0) + Index(it - ghost_nodes.begin());
}

Index Model::checked_slot(Index n) const {
  const Index s = local_slot(n);
  if (s < 0)
    throw std::out_of_range("node " + std::to_string(n) + " is neither owned by rank " + std::to_string(rank()) +
                            " nor one of its ghosts");
  return s;
}

}  // namespace linkfem
