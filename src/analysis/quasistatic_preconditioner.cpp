// The linear solver inside the quasi-static Newton iterations (quasistatic.hpp):
// GMRES on the Jacobian, preconditioned by the stabilised Jacobian P_,
// factorised directly (MUMPS LU) for the smallest cells and by GAMG (block
// size 6, the rigid-body near null space) beyond; and the direct solver that
// a step falls back to when GAMG leaves GMRES short (fallback_direct()).
#include "analysis/quasistatic.hpp"

namespace linkfem {

void QuasiStaticSolver::use_direct_factorisation(PC pc) {
  LF_PETSC(PCSetType(pc, PCLU));
#if defined(PETSC_HAVE_MUMPS)
  LF_PETSC(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
#endif
}

bool QuasiStaticSolver::fallback_direct(SNESConvergedReason reason, PetscInt its, long step) {
  // Past the peak the consistent tangent is indefinite and, near separation,
  // nearly singular; an AMG preconditioner built for the elastic operator may
  // then leave GMRES short of its tolerance (measured at N = 400: DIVERGED_ITS
  // on the first softening steps). A factorisation is exact for the stabilised
  // Jacobian, so GMRES converges again; it is dear (O(N^2) for a 3D periodic
  // cell), hence only for the step that needs it. It is a second KSP (options
  // prefix direct_), swapped in, so the first keeps its set-up for later steps.
  if (reason != SNES_DIVERGED_LINEAR_SOLVE || !settings_.control.direct_retry || direct_retry_ || !fault_.empty())
    return false;
  KSP ksp;
  PC pc;
  LF_PETSC(SNESGetKSP(snes_, &ksp));
  LF_PETSC(KSPGetPC(ksp, &pc));
  PetscBool factor = PETSC_FALSE;
  LF_PETSC(PetscObjectTypeCompareAny((PetscObject)pc, &factor, PCLU, PCCHOLESKY, ""));
  if (factor) return false;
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
    notice_("retry: step " + std::to_string(step) + " (" + rejection_reason(reason, its) +
            ") with a direct factorisation of the Jacobian");
  return true;
}

void QuasiStaticSolver::restore_preconditioner() {
  if (!direct_retry_) return;
  direct_retry_ = false;
  LF_PETSC(SNESSetKSP(snes_, iterative_ksp_));
  iterative_ksp_.reset();
  // The factorisation is not kept between steps: it is memory of O(N^{4/3}).
  LF_PETSC(KSPReset(direct_ksp_));
}

}  // namespace linkfem
