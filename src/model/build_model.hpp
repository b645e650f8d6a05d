#pragma once
/// From validated input to the distributed model: link search (or explicit links),
/// rattler removal, node numbering and ownership, this rank's elements.
#include <mpi.h>

#include "model/model.hpp"
#include "model/model_input.hpp"

namespace linkfem {

/// Collective over comm. Throws InputError when the packing gives no links.
Model build_model(const ModelInput& input, MPI_Comm comm);

/// Facet area of a link between radii ri and rj: π min(ri, rj)² (= π R², (1)).
double default_link_area(double ri, double rj);

}  // namespace linkfem
