#include "analysis/quasistatic_solution.hpp"

namespace linkfem {

void CommittedSolution::capture(QuasiStaticSolver& solver) {
  model_ = &solver.model();
  history_ = &solver.history();
  Vec u = solver.displacement();
  PetscInt n = 0;
  const PetscScalar* a;
  LF_PETSC(VecGetLocalSize(u, &n));
  LF_PETSC(VecGetArrayRead(u, &a));
  u_.assign(a, a + n);
  LF_PETSC(VecRestoreArrayRead(u, &a));
  // At the committed u from the committed history the trial history the
  // evaluation writes equals the committed one (no step is in progress).
  links_.assign(model_->links.size(), {});
  solver.assembler().for_each_link(u, [&](const LinkState& ls) { links_[ls.index] = {ls.strain, ls.stress}; });
}

}  // namespace linkfem
