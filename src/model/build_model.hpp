#pragma once
/// From validated input to the distributed model: link search (or explicit links),
/// rattler removal, node numbering and ownership, this rank's elements.
#include <mpi.h>

#include "model/model.hpp"
#include "model/model_input.hpp"
#include "model/partition.hpp"

namespace linkfem {

/// Collective over comm. Throws InputError when the packing gives no links.
/// Nodes are partitioned over the ranks of comm by `method` (METIS by default).
Model build_model(const ModelInput& input, MPI_Comm comm, PartitionMethod method = PartitionMethod::Metis);

/// Facet area of a link between radii ri and rj: π min(ri, rj)² (= π R², (1)).
double default_link_area(double ri, double rj);

}  // namespace linkfem
