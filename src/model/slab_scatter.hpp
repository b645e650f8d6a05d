#pragma once
/// First step of the distributed set-up: rank 0 holds the packing it read or
/// generated and deals the particles out by slabs of equal width along x. A
/// rank receives its slab's particles and, as a halo, every particle within
/// `halo` of the slab (through the periodic boundary too), so it can find all
/// links of its own particles without asking anybody.
#include <mpi.h>

#include <vector>

#include "elements/link_element.hpp"
#include "packing/packing.hpp"

namespace linkfem {

/// One rank's copies: its slab's particles and its halo, ascending input index.
struct SlabParticles {
  Index n_total = 0;           ///< particles in the whole packing
  Vec3 cell = Vec3::Zero();
  std::vector<Index> id;       ///< input index of each copy
  std::vector<char> own;       ///< 1: in this rank's slab; 0: halo
  Packing local;               ///< the copies' centres and radii, with the whole cell
};

/// The slab (rank) of a centre at x (along the x axis of a cell of side cx).
int slab_of(double x, double cx, int size);

/// Collective over comm. `on_root` is read on rank 0 only. `halo` ≥ the
/// largest centre distance of a link. With `all_on_root` rank 0 gets every
/// particle as its own (links given one by one in the deck are built there).
SlabParticles scatter_by_slab(const Packing& on_root, double halo, bool all_on_root, MPI_Comm comm);

}  // namespace linkfem
