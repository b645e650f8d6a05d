#include "analysis/homogenization_operators.hpp"

#include <petscksp.h>

namespace linkfem {

HomogenizationOperators::HomogenizationOperators(const Model& model, bool reuse)
    : model_(model), reuse_(reuse), history_(model), assembler_(model, history_) {
  u_ = assembler_.create_vector();
  LF_PETSC(VecZeroEntries(u_));
}

Mat HomogenizationOperators::assemble_stiffness() {
  // MatZeroEntries keeps the pattern: the same adds in the same order give the
  // same values as a matrix made afresh.
  if (!reuse_ || !K_) K_ = assembler_.create_matrix();
  assembler_.assemble(u_, nullptr, K_, TangentKind::Elastic);
  return K_;
}

void HomogenizationOperators::set_up_solver(std::string* description) {
  const bool first = !reuse_ || setups_ == 0;
  // All six strains are prescribed: the solve needs only the particle block.
  // Assembled without the control couplings, it has no dense row, and after the
  // constraints it equals the constrained full K entry by entry.
  if (first) Kp_ = assembler_.create_matrix(Coupling::ParticlesOnly);
  assembler_.assemble(u_, nullptr, Kp_, TangentKind::Elastic, Coupling::ParticlesOnly);
  cons_ = make_constraints(model_, {0, 1, 2, 3, 4, 5}, K_);
  // K_c and P are made by the same functions every time; on reuse their values
  // go into the matrices the KSP already holds (same pattern by construction),
  // which leaves the solver's pattern-dependent set-up valid.
  PetscMat Kc = constrained_copy(Kp_, cons_);
  if (first)
    Kc_ = std::move(Kc);
  else
    LF_PETSC(MatCopy(Kc, Kc_, SAME_NONZERO_PATTERN));
  PetscMat P = stabilised_copy(model_, K_, Kc_, cons_, stabilization_from_options());
  if (first)
    P_ = std::move(P);
  else
    LF_PETSC(MatCopy(P, P_, SAME_NONZERO_PATTERN));
  if (first) {
    ksp_ = make_linear_solver(model_, Kc_, P_, &description_);
    LF_PETSC(KSPSetInitialGuessNonzero(ksp_, PETSC_TRUE));
    // GAMG could keep its prolongators too (-pc_gamg_reuse_interpolation true),
    // but a prolongator made for another k_S/k_N is a different preconditioner:
    // CG then stops at another point within its tolerance, and D_e moves by
    // ~1e-10 relative (measured, tests/unit/test_sweep_reuse.cpp). Off unless
    // asked for, so that reuse never changes a result.
    PetscBool set = PETSC_FALSE;
    LF_PETSC(PetscOptionsHasName(nullptr, nullptr, "-pc_gamg_reuse_interpolation", &set));
    PC pc;
    LF_PETSC(KSPGetPC(ksp_, &pc));
    if (!set) LF_PETSC(PCGAMGSetReuseInterpolation(pc, PETSC_FALSE));
  } else {
    // Same objects, new values: PCSetUp sees an unchanged nonzero state and
    // takes the SAME_NONZERO_PATTERN path (numeric refactorisation only).
    LF_PETSC(KSPSetOperators(ksp_, Kc_, P_));
  }
  LF_PETSC(KSPSetUp(ksp_));
  ++setups_;
  if (description) *description = description_;
}

}  // namespace linkfem
