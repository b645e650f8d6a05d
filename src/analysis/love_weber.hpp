#pragma once
/// The Love–Weber average of the link forces, σ = (1/V) Σ sym(F ⊗ l) over
/// every link of every rank (docs/model.md §2): the macroscopic stress of a
/// state seen by all links, interior ones too, not only through the reactions.
#include <mpi.h>

#include "analysis/elastic_constants.hpp"
#include "elements/particle_link.hpp"
#include "fem/assembler.hpp"

namespace linkfem {

class LoveWeberSum {
 public:
  void add(const LinkState& ls) {
    const auto& pl = ls.link->element->link();
    sum_ += pl.facet_force(ls.stress) * (2.0 * pl.half_branch()).transpose();
  }
  /// The stress (Voigt) of the links added on all ranks. Collective.
  Vec6 stress(MPI_Comm comm, double volume) const {
    Mat3 s = sum_;
    MPI_Allreduce(MPI_IN_PLACE, s.data(), 9, MPI_DOUBLE, MPI_SUM, comm);
    return voigt(0.5 * (s + s.transpose()) / volume);
  }

 private:
  Mat3 sum_ = Mat3::Zero();
};

}  // namespace linkfem
