// The retries of one quasi-static step (quasistatic.hpp): what is tried, in
// order, before the step is cut.
//  1. Newton with the line search in use (backtracking by default) and the
//     consistent tangent;
//  2. the same with full Newton steps (kinks of the damage law, see
//     fallback_line_search());
//  3. under strain control, Newton with the secant Jacobian (fallback_secant()).
// Any of them whose linear solve fails with an iterative preconditioner is
// repeated with a direct factorisation, which then serves the rest of the step
// (fallback_direct()).
// Every attempt starts from the same predictor (xbar_) and is judged by the
// same residual test, so whichever converges has found an equilibrium of the
// same step; only the way there differs.
#include "analysis/quasistatic.hpp"

namespace linkfem {

bool stalled_newton(SNESConvergedReason reason) {
  return reason == SNES_DIVERGED_LINE_SEARCH || reason == SNES_DIVERGED_MAX_IT || reason == SNES_DIVERGED_DTOL ||
         reason == SNES_DIVERGED_LOCAL_MIN;
}

SNESConvergedReason QuasiStaticSolver::attempt(PetscInt* its, PetscInt* lits) {
  LF_PETSC(VecCopy(xbar_, x_));
  history_.rollback();
  fault_.clear();
  const double t0 = MPI_Wtime();
  const PetscErrorCode solved = SNESSolve(snes_, nullptr, x_);
  // A callback's exception is the error itself, not PETSc's report of where SNESSolve stopped.
  if (solved && thrown_) std::rethrow_exception(std::exchange(thrown_, nullptr));
  LF_PETSC(solved);
  work_stats_.total_s += MPI_Wtime() - t0;
  SNESConvergedReason reason;
  PetscInt n = 0, l = 0;
  LF_PETSC(SNESGetConvergedReason(snes_, &reason));
  LF_PETSC(SNESGetIterationNumber(snes_, &n));
  LF_PETSC(SNESGetLinearSolveIterations(snes_, &l));
  *its += n, *lits += l;
  work_stats_.newton_its += n;
  work_stats_.krylov_its += l;
  return reason;
}

SNESConvergedReason QuasiStaticSolver::solve_step(long step, PetscInt* its, PetscInt* lits) {
  *its = 0, *lits = 0;
  PetscInt n0 = 0;
  auto attempt_or_direct = [&] {
    const PetscInt before = *its;
    SNESConvergedReason r = attempt(its, lits);
    if (r <= 0 && fallback_direct(r, *its - before, step)) r = attempt(its, lits);
    return r;
  };
  SNESConvergedReason reason = attempt_or_direct();
  if (reason <= 0 && fallback_line_search(reason, *its, step)) {
    n0 = *its;
    reason = attempt_or_direct();
    restore_line_search();
  }
  if (reason <= 0 && fallback_secant(reason, *its - n0, step)) {
    // The secant Jacobian is positive, as the elastic one GAMG is made for:
    // back to the preconditioner chosen, the factorisation only if it fails.
    restore_preconditioner();
    reason = attempt_or_direct();
    jacobian_kind_ = settings_.tangent;
    restore_line_search();
  }
  restore_preconditioner();
  return reason;
}

bool QuasiStaticSolver::fallback_line_search(SNESConvergedReason reason, PetscInt its, long step) {
  // Past the peak the residual is only piecewise smooth: a link switching
  // between softening (negative tangent, (34)) and unloading along its secant
  // puts a kink into F within one Newton step. The backtracking line search
  // then finds no decrease of |F| along the Newton direction and shrinks the
  // step to nothing (DIVERGED_LINE_SEARCH, or MAX_IT with λ ~ 1e-7), whatever
  // the load step: cutting cannot help. Full Newton steps jump over the kink
  // onto the branch the tangent predicted and converge like a semismooth
  // Newton method; the residual test is the same, so what they accept is an
  // equilibrium all the same. Not for failures full steps cannot mend.
  if (line_search_ == SNESLINESEARCHBASIC || !fault_.empty()) return false;
  if (!stalled_newton(reason)) return false;
  SNESLineSearch ls;
  LF_PETSC(SNESGetLineSearch(snes_, &ls));
  LF_PETSC(SNESLineSearchSetType(ls, SNESLINESEARCHBASIC));
  LF_PETSC(SNESSetTolerances(snes_, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT, 2 * max_it_, PETSC_DEFAULT));
  if (notice_)
    notice_("retry: step " + std::to_string(step) + " (" + rejection_reason(reason, its) +
            ") with full Newton steps (line search basic)");
  return true;
}

void QuasiStaticSolver::restore_line_search() {
  SNESLineSearch ls;
  LF_PETSC(SNESGetLineSearch(snes_, &ls));
  LF_PETSC(SNESLineSearchSetType(ls, line_search_.c_str()));
  LF_PETSC(SNESSetTolerances(snes_, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT, max_it_, PETSC_DEFAULT));
}

bool QuasiStaticSolver::fallback_secant(SNESConvergedReason reason, PetscInt its, long step) {
  // Near separation (bench/RESULTS.md, "Following the softening"): the links
  // across the crack all sit at the kink of (34) between softening (tangent
  // −σ_N/ε_f < 0) and unloading along the secant ((1 − ω) k_N > 0), and the crack faces slide (large free E_xy) on links at
  // their shear cap, whose tangent is zero along the slip. The consistent
  // Jacobian is then nearly singular and wrong on one side of each kink:
  // Newton overshoots by ~10x (the line search keeps λ ≈ 0.1, then stalls at
  // 1e-3), full steps cycle, and no step size helps (1/1024 of the nominal
  // increment fails too). The secant Jacobian (damaged secant (1 − ω) k_N in
  // the normal direction, k_S c/|σ_trial| in shear) is positive on both sides
  // of every kink: the iteration converges only linearly but does not cycle
  // (with full steps; a backtracking line search stalls with it too).
  // Under strain control only: with the dissipation constraint the secant
  // iteration drifts away, and that control falls back to the
  // driven strain by itself when it cannot go on.
  if (settings_.control.secant_max_it <= 0 || dissipation_ || !fault_.empty() ||
      settings_.tangent != TangentKind::Consistent)
    return false;
  // GMRES failing even with the factorisation: the tangent is that nearly
  // singular; the secant Jacobian is not.
  const bool singular = reason == SNES_DIVERGED_LINEAR_SOLVE && direct_retry_;
  if (!stalled_newton(reason) && !singular) return false;
  // Full steps: the secant iteration (x ← x − K_s⁻¹ F) is a fixed-point
  // iteration; a backtracking search on |F| stalls at the kinks as Newton's did.
  jacobian_kind_ = TangentKind::Secant;
  SNESLineSearch ls;
  LF_PETSC(SNESGetLineSearch(snes_, &ls));
  LF_PETSC(SNESLineSearchSetType(ls, SNESLINESEARCHBASIC));
  LF_PETSC(SNESSetTolerances(snes_, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT,
                             PetscInt(settings_.control.secant_max_it), PETSC_DEFAULT));
  if (notice_)
    notice_("retry: step " + std::to_string(step) + " (" + rejection_reason(reason, its) +
            ") with the secant Jacobian (up to " + std::to_string(settings_.control.secant_max_it) +
            " iterations)");
  return true;
}

}  // namespace linkfem
