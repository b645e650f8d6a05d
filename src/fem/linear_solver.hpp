#pragma once
/// The linear-algebra pieces shared by the analyses: prescribed DOFs, the
/// stabilised preconditioning matrix that keeps zero-energy modes (docs/model.md §1)
/// away from the factorisation, and the KSP with size-dependent defaults.
#include <string>
#include <vector>

#include "fem/petsc_handles.hpp"
#include "model/model.hpp"

namespace linkfem {

/// DOFs with prescribed values (global indices owned by this rank).
struct Constraints {
  std::vector<PetscInt> rows;
  double diagonal = 1.0;  ///< value put on the diagonal of a prescribed row
};

/// Rows of the 3 translations of the pinned particle and the chosen macro-strain
/// components (indices 0..5 into {Ex, Ey, Ez, Eyz, Ezx, Exy}), this rank's part.
Constraints make_constraints(const Model& m, const std::vector<int>& prescribed_strains, Mat K);

/// v = e_row, the unit vector of global row `row`. Collective.
void set_unit_vector(Vec v, PetscInt row);

/// Zeroes v on the prescribed rows of c (this rank's).
void zero_prescribed_rows(Vec v, const Constraints& c);

/// Right-hand side for prescribed values x̄ (zero elsewhere): b = −K x̄ on the
/// free rows, diagonal·x̄ on the prescribed ones (matching constrained_copy).
void prescribed_rhs(Mat K, Vec xbar, const Constraints& c, Vec b);

/// The same for a product K x̄ computed beforehand (`k_xbar` may be `b`).
void prescribed_rhs_from_product(Vec k_xbar, Vec xbar, const Constraints& c, Vec b);

/// KSPSolve that throws (naming `what`, the reason in words and the iteration
/// count) unless it converged, and also when the right-hand side or the
/// solution holds NaN or ±inf (naming the quantity and the DOF of the model's
/// layout); returns the iteration count. Collective.
int solve_or_throw(const Model& m, KSP ksp, Vec b, Vec x, const std::string& what);

/// K with the prescribed rows and columns replaced by diagonal·I.
PetscMat constrained_copy(Mat K, const Constraints& c);

/// Kc + ε·diag(s): s is, per DOF component (u, v, w, φx, φy, φz), the mean diagonal
/// of K over the particles, so the shift is scale free. Zero on prescribed rows
/// and on the control node. The Krylov solver then iterates on the exact Kc,
/// preconditioned by the factorised stabilised matrix: the zero-energy modes are
/// never factorised, and the result is the ε → 0 limit.
PetscMat stabilised_copy(const Model& m, Mat K, Mat Kc, const Constraints& c, double eps);

/// The diagonal ε·s that stabilised_copy adds (zero on prescribed rows and the
/// control node), for stabilising a matrix in place.
PetscVec stabilisation_shift(const Model& m, Mat K, const Constraints& c, double eps);

/// A component whose mean diagonal is below this fraction of the translations'
/// (times R² for rotations) is taken to have no stiffness of its own
/// (stabilisation_shift): rounding leaves ~1e-32 there, a genuine soft
/// component (k_S/k_N ≥ 1e-20 is still solved as itself) far more.
constexpr double kNegligibleStiffness = 1e-24;

/// This rank's rows of the DOF components of K that have no stiffness of their
/// own (mean diagonal below kNegligibleStiffness of the borrowed scale: the
/// rotations when k_S = 0): every such row is a zero-energy mode. Collective.
std::vector<PetscInt> rows_without_stiffness(const Model& m, Mat K);

/// The stiffness unit of K: the power of two nearest below the mean diagonal
/// of its translation DOFs. Dividing K by it (exact in floating point) puts the
/// solver's numbers near 1 whatever the units of k_N, A and L, so that a cell
/// with k_N = 1e-300 is solved like one with k_N = 1. Collective.
double stiffness_unit(const Model& m, Mat K);

/// The operator x ↦ P x − diag(shift) x, matrix-free: with P stabilised in
/// place (Kc + diag(shift)) it applies Kc exactly, so one stored matrix serves
/// as both the Krylov operator and the preconditioning matrix. Keeps references
/// to P and shift.
PetscMat unshifted_operator(Mat P, Vec shift);

/// Near null space for AMG on a matrix laid out like P (6 DOFs per node, the
/// control node last): the 6 rigid-body motions of the whole assembly
/// (translations; rotations u = ω × x with φ = ω), zero on the control node.
PetscNullSpace rigid_body_modes(const Model& m, Mat P);

/// The linear solver for operator A with preconditioning matrix P. Defaults:
/// CG to the relative (true) residual `rtol`; sparse Cholesky (MUMPS) for small
/// systems, GAMG with the rigid-body near null space beyond; every -ksp_/-pc_
/// option overrides. Returns its description.
PetscKSP make_linear_solver(const Model& m, Mat A, Mat P, std::string* description, double rtol = 1e-12);

/// The homogenization's residual tolerance. Its D_e comes from the energy form
/// x_iᵀ K x_k, whose error is quadratic in the solver's, so 1e-10 gives D_e to
/// ~1e-12 (docs/architecture.md; bench/RESULTS.md, "energy form of D_e").
constexpr double kHomogenizationRtol = 1e-10;

/// Sets -<prefix><name> to value in the options database unless the user gave it.
void default_option(const std::string& prefix, const char* name, const char* value);

/// LinkFEM's GAMG coarsening defaults for the solver under `prefix` (graph
/// threshold 0.01, squared graph on two levels; see linear_solver.cpp), to be
/// set before the solver reads its options.
void default_gamg_coarsening(const std::string& prefix);

/// GAMG's λ_max estimate for the Chebyshev smoothers: 50 Krylov iterations
/// (see linear_solver.cpp), read when the preconditioner is set up.
void default_gamg_eigen_estimate(const std::string& prefix);

/// Number of zero-energy modes of Kc (its nullity), from MUMPS's null-pivot
/// detection on an LDLᵀ factorisation; -1 if MUMPS is not available.
long count_zero_energy_modes(Mat Kc);

/// Input indices of the particles that take part in zero-energy modes: one
/// application of the stabilised preconditioner to a random vector amplifies the
/// modes' components by ~1/ε, so the nodes whose DOFs stand out are the
/// mechanism (at most `max_count`, sorted; collective).
std::vector<Index> mechanism_particles(const Model& m, KSP ksp, const Constraints& c, size_t max_count);

/// Stabilisation ε from -linkfem_stabilization (default 1e-8).
double stabilization_from_options();

}  // namespace linkfem
