#pragma once
/// The operators of an elastic homogenization (MODEL.md §3), kept between runs
/// on one model: K (all couplings, for the reactions), the particle block K_c
/// with the six strains and the pinned translations prescribed, the stabilised
/// preconditioning matrix P and the KSP.
///
/// A k_S/k_N sweep changes only the link materials: the link graph, the DOF
/// layout and so the nonzero patterns stay. With reuse on, a later set-up
/// refills the values of the same matrices (no second preallocation) and hands
/// them to the same KSP, so the solver redoes only what depends on the values:
/// MUMPS keeps its symbolic Cholesky analysis (ordering, elimination tree) and
/// refactorises numerically. GAMG rebuilds its hierarchy from the new values
/// unless -pc_gamg_reuse_interpolation true asks it to keep the prolongators
/// (faster set-up, but another preconditioner: results then move within the
/// solver's tolerance, ~1e-10). By default the matrices' values are bit for bit
/// those of a set-up from scratch, and so are the results.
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
  Mat assemble_stiffness();
  /// After assemble_stiffness(): the constraints, K_c, P and the KSP for the
  /// current values, and KSPSetUp. `description` (may be null) gets the
  /// solver's name, e.g. "cg + gamg". Collective.
  void set_up_solver(std::string* description);

  Assembler& assembler() { return assembler_; }
  Mat stiffness() const { return K_; }
  Mat constrained() const { return Kc_; }
  KSP solver() const { return ksp_; }
  const Constraints& constraints() const { return cons_; }
  /// Set-ups done so far (the first creates everything).
  int setups() const { return setups_; }

 private:
  const Model& model_;
  bool reuse_;
  HistoryStore history_;  // elastic links keep none; the assembler wants one
  Assembler assembler_;
  PetscVec u_;  // zero: the tangent at the reference state
  PetscMat K_, Kp_, Kc_, P_;
  PetscKSP ksp_;
  Constraints cons_;
  std::string description_;
  int setups_ = 0;
};

}  // namespace linkfem
