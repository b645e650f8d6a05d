#pragma once
/// The operators of an elastic homogenization (docs/model.md §3), kept between runs
/// on one model. Memory is the limit of large cells, so one matrix of the
/// particle block is stored: P, assembled without the control couplings, with
/// the six strains and the pinned translations prescribed and the stabilising
/// diagonal (linear_solver.hpp) added in place. The Krylov operator K_c is
/// P minus that diagonal, applied matrix-free. The full K (with the dense
/// macro-strain rows) is needed only for the six columns of the strain
/// couplings K e_k: the right-hand sides of the load cases and, by symmetry of
/// K, the reactions e_iᵀ K x = (K e_i)·x. It is freed once they are taken
/// (kept, with reuse, for its pattern).
///
/// A k_S/k_N sweep changes only the link materials: the link graph, the DOF
/// layout and so the nonzero patterns stay. With reuse on, a later set-up
/// refills the values of the same matrices (no second preallocation) and hands
/// them to the same KSP, so the solver redoes only what depends on the values:
/// MUMPS keeps its symbolic Cholesky analysis and refactorises numerically;
/// GAMG rebuilds its hierarchy unless -pc_gamg_reuse_interpolation true keeps
/// the prolongators (another preconditioner: results then move within the
/// solver's tolerance, ~1e-10). By default the values, and so the results, are
/// bit for bit those of a set-up from scratch.
#include <string>

#include "fem/assembler.hpp"
#include "fem/history.hpp"
#include "fem/linear_solver.hpp"
#include "fem/petsc_handles.hpp"
#include "model/model.hpp"

namespace linkfem {

class HomogenizationOperators {
 public:
  /// `reuse` false: every set-up starts from scratch (creates, preallocates,
  /// builds a new KSP), as a single homogenization does.
  HomogenizationOperators(const Model& model, bool reuse);
  HomogenizationOperators(const HomogenizationOperators&) = delete;
  HomogenizationOperators& operator=(const HomogenizationOperators&) = delete;

  /// Assemble K (all couplings) at u = 0 for the model's current link materials. Collective.
  /// K is stored divided by stiffness_unit() (fem/linear_solver.hpp), and so
  /// are P, K_c and the strain couplings.
  Mat assemble_stiffness();
  /// The unit the stored matrices are in (set by assemble_stiffness()).
  double stiffness_unit() const { return unit_; }
  /// After assemble_stiffness(): the constraints, the strain couplings, P, the
  /// operator and the KSP for the current values, and KSPSetUp. Without reuse
  /// this frees K. `description` (may be null) gets the solver's name, e.g.
  /// "cg + gamg". Collective.
  void set_up_solver(std::string* description);

  Assembler& assembler() { return assembler_; }
  /// K e_k, k = 0..5: column k of the strain couplings (all rows). After set_up_solver().
  Vec strain_coupling(int k) const { return coupling_[k]; }
  /// A copy of K_c (assembled), for the zero-energy mode count of small cells.
  PetscMat constrained_copy() const;
  KSP solver() const { return ksp_; }
  /// K_c, the Krylov operator (P minus the stabilising diagonal). After set_up_solver().
  Mat operator_matrix() const { return A_; }
  const Constraints& constraints() const { return cons_; }
  /// Set-ups done so far (the first creates everything).
  int setups() const { return setups_; }

 private:
  const Model& model_;
  bool reuse_;
  HistoryStore history_;  // elastic links keep none; the assembler wants one
  Assembler assembler_;
  PetscVec u_;  // zero: the tangent at the reference state
  PetscMat K_, P_, A_;
  PetscVec shift_;
  PetscVec coupling_[6];
  PetscKSP ksp_;
  Constraints cons_;
  std::string description_;
  int setups_ = 0;
  double unit_ = 1.0;
};

}  // namespace linkfem
