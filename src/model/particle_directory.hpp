#pragma once
/// The directory of the input particles during a distributed set-up: rank r
/// holds the entries of a contiguous block of input indices (PETSc's default
/// layout), and every rank's local copies of particles (its own and its halo)
/// are the leaves of a PetscSF whose roots are those entries. Counting a
/// particle's links over all ranks is a reduction to its entry; telling every
/// copy what the entry decided (kept or rattler, node number) is a broadcast.
#include <petscsf.h>

#include <vector>

#include "elements/link_element.hpp"
#include "fem/petsc_handles.hpp"

namespace linkfem {

using PetscStarForest = PetscHandle<PetscSF, PetscSFDestroy>;

class ParticleDirectory {
 public:
  /// Collective over comm: n_particles input particles in all; `local_ids` are
  /// the input indices of this rank's copies (any order, repeats allowed).
  ParticleDirectory(MPI_Comm comm, Index n_particles, const std::vector<Index>& local_ids);

  Index first_entry() const { return first_; }  ///< input index of this rank's first entry
  Index n_entries() const { return n_; }        ///< entries held here
  /// The rank that holds the entry of input particle `id`.
  int owner_of(Index id) const;
  /// Rank r's entries: input indices [first_entry_of(r), first_entry_of(r + 1)).
  Index first_entry_of(int r) const { return ranges_[r]; }

  /// Collective: per entry, the sum of the values of all its copies (one value per local copy).
  std::vector<PetscInt> sum_to_entries(const std::vector<PetscInt>& per_copy) const;
  /// Collective: per local copy, the value of its entry (one value per entry here).
  std::vector<PetscInt> entries_to_copies(const std::vector<PetscInt>& per_entry) const;

 private:
  PetscStarForest sf_;
  Index first_ = 0, n_ = 0, n_copies_ = 0;
  std::vector<Index> ranges_;  ///< rank r holds entries [ranges_[r], ranges_[r+1])
};

}  // namespace linkfem
