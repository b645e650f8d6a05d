#include "model/particle_directory.hpp"

#include <petscis.h>

#include <algorithm>
#include <stdexcept>

namespace linkfem {

ParticleDirectory::ParticleDirectory(MPI_Comm comm, Index n_particles, const std::vector<Index>& local_ids)
    : n_copies_(Index(local_ids.size())) {
  PetscLayout layout;
  LF_PETSC(PetscLayoutCreate(comm, &layout));
  LF_PETSC(PetscLayoutSetSize(layout, PetscInt(n_particles)));
  LF_PETSC(PetscLayoutSetBlockSize(layout, 1));
  LF_PETSC(PetscLayoutSetUp(layout));
  PetscInt lo = 0, hi = 0;
  LF_PETSC(PetscLayoutGetRange(layout, &lo, &hi));
  first_ = lo;
  n_ = hi - lo;
  const PetscInt* ranges = nullptr;
  LF_PETSC(PetscLayoutGetRanges(layout, &ranges));
  int size = 1;
  MPI_Comm_size(comm, &size);
  ranges_.assign(ranges, ranges + size + 1);
  PetscSFNode* remote = nullptr;
  LF_PETSC(PetscMalloc1(local_ids.size(), &remote));
  for (size_t k = 0; k < local_ids.size(); ++k) {
    PetscMPIInt owner = 0;
    LF_PETSC(PetscLayoutFindOwner(layout, PetscInt(local_ids[k]), &owner));
    remote[k].rank = owner;
    remote[k].index = PetscInt(local_ids[k]) - ranges[owner];
  }
  LF_PETSC(PetscLayoutDestroy(&layout));
  LF_PETSC(PetscSFCreate(comm, sf_.out()));
  LF_PETSC(PetscSFSetGraph(sf_, PetscInt(n_), PetscInt(local_ids.size()), nullptr, PETSC_OWN_POINTER, remote,
                           PETSC_OWN_POINTER));
  LF_PETSC(PetscSFSetUp(sf_));
}

int ParticleDirectory::owner_of(Index id) const {
  return int(std::upper_bound(ranges_.begin(), ranges_.end(), id) - ranges_.begin()) - 1;
}

std::vector<PetscInt> ParticleDirectory::sum_to_entries(const std::vector<PetscInt>& per_copy) const {
  if (Index(per_copy.size()) != n_copies_) throw std::logic_error("sum_to_entries: one value per local copy");
  std::vector<PetscInt> entries(size_t(n_), 0);
  LF_PETSC(PetscSFReduceBegin(sf_, MPIU_INT, per_copy.data(), entries.data(), MPI_SUM));
  LF_PETSC(PetscSFReduceEnd(sf_, MPIU_INT, per_copy.data(), entries.data(), MPI_SUM));
  return entries;
}

std::vector<PetscInt> ParticleDirectory::entries_to_copies(const std::vector<PetscInt>& per_entry) const {
  if (Index(per_entry.size()) != n_) throw std::logic_error("entries_to_copies: one value per entry");
  std::vector<PetscInt> copies(size_t(n_copies_), 0);
  LF_PETSC(PetscSFBcastBegin(sf_, MPIU_INT, per_entry.data(), copies.data(), MPI_REPLACE));
  LF_PETSC(PetscSFBcastEnd(sf_, MPIU_INT, per_entry.data(), copies.data(), MPI_REPLACE));
  return copies;
}

}  // namespace linkfem
