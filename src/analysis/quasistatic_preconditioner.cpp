// The linear solver inside the quasi-static Newton iterations (quasistatic.hpp):
// GMRES on the Jacobian, preconditioned by the stabilised Jacobian P_,
// factorised directly (MUMPS LU) for the smallest cells and beyond by GAMG on
// the particles with the six frame strains exact (their Schur complement); and the direct
// solver that a step falls back to when GAMG leaves GMRES short
// (fallback_direct()).
#include <mpi.h>

#include <algorithm>
#include <vector>

#include "analysis/quasistatic.hpp"
#include "fem/frame_schur.hpp"
#include "fem/linear_solver.hpp"

namespace linkfem {

void QuasiStaticSolver::use_direct_factorisation(PC pc) {
  LF_PETSC(PCSetType(pc, PCLU));
#if defined(PETSC_HAVE_MUMPS)
  LF_PETSC(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
#endif
}

// Why split: the frame-strain rows couple to every particle that has a periodic
// link, so they are dense; GAMG on the whole Jacobian carries them into every
// coarse level, whose Galerkin products slow down with them (bench/RESULTS.md,
// "Quasi-static"). Split off, the particle block is as sparse as the
// homogenization's and gets the same GAMG (block size 6, rigid-body near null
// space, LinkFEM's coarsening defaults); the frame strains are then treated
// exactly through their 6 × 6 Schur complement (fem/frame_schur.hpp), whose
// coupling an additive split leaves out, paid for in Krylov iterations
// (bench/RESULTS.md, "Frame Schur complement").
void QuasiStaticSolver::use_split_preconditioner(PC pc) {
  PetscInt lo, hi;
  LF_PETSC(MatGetOwnershipRange(P_, &lo, &hi));
  std::vector<PetscInt> particle_rows, frame_rows;
  for (PetscInt r = lo; r < hi; ++r) (r >= e0_ ? frame_rows : particle_rows).push_back(r);
  PetscIS particles, frame;
  LF_PETSC(ISCreateGeneral(model_.comm, PetscInt(particle_rows.size()), particle_rows.data(), PETSC_COPY_VALUES,
                           particles.out()));
  LF_PETSC(ISSetBlockSize(particles, kDofsPerNode));
  LF_PETSC(ISCreateGeneral(model_.comm, PetscInt(frame_rows.size()), frame_rows.data(), PETSC_COPY_VALUES,
                           frame.out()));
  // The rigid-body modes the constructor attached to P_, restricted to the
  // particle rows (their frame entries are zero, so the restriction stays
  // orthonormal).
  PetscNullSpace nsp;
  {
    MatNullSpace whole;
    LF_PETSC(MatGetNearNullSpace(P_, &whole));
    PetscBool has_constant;
    PetscInt n;
    const Vec* modes;
    LF_PETSC(MatNullSpaceGetVecs(whole, &has_constant, &n, &modes));
    std::vector<PetscVec> sub(static_cast<size_t>(n));
    std::vector<Vec> raw(static_cast<size_t>(n));
    for (PetscInt k = 0; k < n; ++k) {
      Vec view;
      LF_PETSC(VecGetSubVector(modes[k], particles, &view));
      LF_PETSC(VecDuplicate(view, sub[k].out()));
      LF_PETSC(VecCopy(view, sub[k]));
      LF_PETSC(VecRestoreSubVector(modes[k], particles, &view));
      raw[k] = sub[k];
    }
    LF_PETSC(MatNullSpaceCreate(model_.comm, PETSC_FALSE, n, raw.data(), nsp.out()));
  }
  const char* prefix = nullptr;
  LF_PETSC(PCGetOptionsPrefix(pc, &prefix));
  const std::string p = std::string(prefix ? prefix : "") + "particles_";
  default_gamg_coarsening(p);
  default_gamg_eigen_estimate(p);
  use_frame_schur_preconditioner(pc, particles, frame, nsp, p);
}

void QuasiStaticSolver::refresh_preconditioner(Mat J, Mat P) {
  // The preconditioner is kept across Newton iterations and steps while it
  // serves: P_ is left untouched (PETSc then skips the set-up) until a linear
  // solve fails or takes more than twice the iterations of the first solve
  // after the last set-up (at least kLagIterations).
  KSP ksp;
  LF_PETSC(SNESGetKSP(snes_, &ksp));
  PetscInt last = 0;
  KSPConvergedReason kr_reason = KSP_CONVERGED_ITERATING;
  LF_PETSC(KSPGetIterationNumber(ksp, &last));
  LF_PETSC(KSPGetConvergedReason(ksp, &kr_reason));
  if (rebuild_its_ < 0) rebuild_its_ = std::max<PetscInt>(kLagIterations, 2 * last);  // first solve after a set-up
  else if (kr_reason < 0 || last > rebuild_its_) rebuild_pc_ = true;
  if (!rebuild_pc_) return;
  const double t1 = MPI_Wtime();
  LF_PETSC(MatCopy(J, P, SAME_NONZERO_PATTERN));
  LF_PETSC(MatDiagonalSet(P, shift_, ADD_VALUES));
  LF_PETSC(KSPSetOperators(ksp, J, P));
  LF_PETSC(KSPSetUp(ksp));
  work_stats_.pc_setup_s += MPI_Wtime() - t1;
  ++work_stats_.pc_setups;
  rebuild_pc_ = false;
  rebuild_its_ = -1;
}

bool QuasiStaticSolver::fallback_direct(SNESConvergedReason reason, PetscInt its, long step) {
  // Past the peak the consistent tangent is indefinite and, near separation,
  // nearly singular; an AMG preconditioner built for the elastic operator may
  // then leave GMRES short of its tolerance on the first softening steps
  // (bench/RESULTS.md, "Quasi-static"). A factorisation is exact for the stabilised
  // Jacobian, so GMRES converges again; it is dear (O(N^2) for a 3D periodic
  // cell), hence only for the step that needs it. It is a second KSP (options
  // prefix direct_), swapped in, so the first keeps its set-up for later steps.
  // Beyond kDirectRetryDofs a factorisation (O(n²) work for a 3D periodic
  // cell) costs more than cutting the step (bench/RESULTS.md, "Quasi-static").
  if (reason != SNES_DIVERGED_LINEAR_SOLVE || !settings_.control.direct_retry || direct_retry_ || !fault_.empty() ||
      model_.n_nodes() * kDofsPerNode > kDirectRetryDofs)
    return false;
  KSP ksp;
  PC pc;
  LF_PETSC(SNESGetKSP(snes_, &ksp));
  LF_PETSC(KSPGetPC(ksp, &pc));
  PetscBool factor = PETSC_FALSE;
  LF_PETSC(PetscObjectTypeCompareAny((PetscObject)pc, &factor, PCLU, PCCHOLESKY, ""));
  if (factor) return false;
  // Named before the swap: afterwards SNES's KSP is the direct one, whose
  // converged reason is that of its last use, not of this failure.
  const std::string why = rejection_reason(reason, its);
  if (!direct_ksp_) {
    PetscReal rtol, abstol, dtol;
    PetscInt maxit;
    LF_PETSC(KSPGetTolerances(ksp, &rtol, &abstol, &dtol, &maxit));
    LF_PETSC(KSPCreate(model_.comm, direct_ksp_.out()));
    LF_PETSC(KSPSetOptionsPrefix(direct_ksp_, "direct_"));
    LF_PETSC(KSPSetType(direct_ksp_, KSPGMRES));
    LF_PETSC(KSPSetTolerances(direct_ksp_, rtol, abstol, dtol, maxit));
    PC dpc;
    LF_PETSC(KSPGetPC(direct_ksp_, &dpc));
    use_direct_factorisation(dpc);
    LF_PETSC(KSPSetFromOptions(direct_ksp_));
  }
  LF_PETSC(PetscObjectReference((PetscObject)ksp));
  iterative_ksp_.reset();
  *iterative_ksp_.out() = ksp;
  LF_PETSC(SNESSetKSP(snes_, direct_ksp_));
  direct_retry_ = true;
  if (notice_)
    notice_("retry: step " + std::to_string(step) + " (" + why + ") with a direct factorisation of the Jacobian");
  return true;
}

void QuasiStaticSolver::restore_preconditioner() {
  if (!direct_retry_) return;
  direct_retry_ = false;
  LF_PETSC(SNESSetKSP(snes_, iterative_ksp_));
  iterative_ksp_.reset();
  // The factorisation is not kept between steps: it is memory of O(N^{4/3}).
  LF_PETSC(KSPReset(direct_ksp_));
  // P_ changed under the factorisation: the iterative preconditioner is stale.
  rebuild_pc_ = true;
}

}  // namespace linkfem
