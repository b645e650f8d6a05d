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
  // In the stiffness unit (a power of two, so exact): the solver's numbers are
  // near 1 whatever the units; homogenize() multiplies the stresses back.
  unit_ = linkfem::stiffness_unit(model_, K_);
  LF_PETSC(MatScale(K_, 1.0 / unit_));
  return K_;
}

void HomogenizationOperators::set_up_solver(std::string* description) {
  const bool first = !reuse_ || setups_ == 0;
  cons_ = make_constraints(model_, {0, 1, 2, 3, 4, 5}, K_);
  const PetscInt e0 = PetscInt(kDofsPerNode * model_.control_node);
  for (int k = 0; k < 6; ++k) {
    if (first) LF_PETSC(MatCreateVecs(K_, nullptr, coupling_[k].out()));
    LF_PETSC(MatGetColumnVector(K_, coupling_[k], e0 + k));
  }
  PetscVec shift = stabilisation_shift(model_, K_, cons_, stabilization_from_options());
  if (first)
    shift_ = std::move(shift);
  else
    LF_PETSC(VecCopy(shift, shift_));  // the operator holds shift_
  if (!reuse_) K_.reset();  // before P exists: the peak is one matrix, not two

  // All six strains are prescribed: the solve needs only the particle block.
  // Assembled without the control couplings, it has no dense row, and after the
  // constraints it equals the constrained full K entry by entry.
  if (first) {
    P_ = assembler_.create_matrix(Coupling::ParticlesOnly);
    // Zeroed rows and columns keep their entries, so a refill on reuse finds
    // the pattern the solver was set up for.
    LF_PETSC(MatSetOption(P_, MAT_KEEP_NONZERO_PATTERN, PETSC_TRUE));
  }
  assembler_.assemble(u_, nullptr, P_, TangentKind::Elastic, Coupling::ParticlesOnly);
  LF_PETSC(MatScale(P_, 1.0 / unit_));
  LF_PETSC(MatZeroRowsColumns(P_, PetscInt(cons_.rows.size()), cons_.rows.data(), cons_.diagonal,
                              nullptr, nullptr));
  LF_PETSC(MatDiagonalSet(P_, shift_, ADD_VALUES));
  if (first) {
    A_ = unshifted_operator(P_, shift_);
    ksp_ = make_linear_solver(model_, A_, P_, &description_, kHomogenizationRtol);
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
    LF_PETSC(KSPSetOperators(ksp_, A_, P_));
  }
  LF_PETSC(KSPSetUp(ksp_));
  ++setups_;
  if (description) *description = description_;
}

PetscMat HomogenizationOperators::constrained_copy() const {
  PetscMat Kc;
  LF_PETSC(MatDuplicate(P_, MAT_COPY_VALUES, Kc.out()));
  PetscVec minus;
  LF_PETSC(VecDuplicate(shift_, minus.out()));
  LF_PETSC(VecCopy(shift_, minus));
  LF_PETSC(VecScale(minus, -1.0));
  LF_PETSC(MatDiagonalSet(Kc, minus, ADD_VALUES));
  return Kc;
}

}  // namespace linkfem
