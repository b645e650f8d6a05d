#include "fem/linear_solver.hpp"

#include <petscmat.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "fem/nonfinite.hpp"
#include "util/linkfem_option.hpp"

namespace linkfem {

Constraints make_constraints(const Model& m, const std::vector<int>& prescribed_strains, Mat K) {
  Constraints c;
  PetscInt lo = 0, hi = 0;
  LF_PETSC(MatGetOwnershipRange(K, &lo, &hi));
  auto add = [&](PetscInt row) {
    if (row >= lo && row < hi) c.rows.push_back(row);
  };
  for (int d = 0; d < 3; ++d) add(PetscInt(kDofsPerNode * m.pinned_node + d));
  for (int s : prescribed_strains) add(PetscInt(kDofsPerNode * m.control_node + s));
  // A diagonal of the size of the matrix's own keeps the conditioning unchanged.
  PetscReal norm = 0;
  LF_PETSC(MatNorm(K, NORM_INFINITY, &norm));
  c.diagonal = norm > 0 ? norm : 1.0;
  return c;
}

void prescribed_rhs(Mat K, Vec xbar, const Constraints& c, Vec b) {
  LF_PETSC(MatMult(K, xbar, b));
  prescribed_rhs_from_product(b, xbar, c, b);
}

void set_unit_vector(Vec v, PetscInt row) {
  LF_PETSC(VecZeroEntries(v));
  PetscInt lo, hi;
  LF_PETSC(VecGetOwnershipRange(v, &lo, &hi));
  if (row >= lo && row < hi) LF_PETSC(VecSetValue(v, row, 1.0, INSERT_VALUES));
  LF_PETSC(VecAssemblyBegin(v));
  LF_PETSC(VecAssemblyEnd(v));
}

void zero_prescribed_rows(Vec v, const Constraints& c) {
  PetscInt lo, hi;
  LF_PETSC(VecGetOwnershipRange(v, &lo, &hi));
  PetscScalar* a;
  LF_PETSC(VecGetArray(v, &a));
  for (PetscInt row : c.rows) a[row - lo] = 0;
  LF_PETSC(VecRestoreArray(v, &a));
}

void prescribed_rhs_from_product(Vec k_xbar, Vec xbar, const Constraints& c, Vec b) {
  if (k_xbar != b) LF_PETSC(VecCopy(k_xbar, b));
  LF_PETSC(VecScale(b, -1.0));
  PetscInt lo, hi;
  LF_PETSC(VecGetOwnershipRange(b, &lo, &hi));
  PetscScalar* bb;
  const PetscScalar* xx;
  LF_PETSC(VecGetArray(b, &bb));
  LF_PETSC(VecGetArrayRead(xbar, &xx));
  for (PetscInt row : c.rows) bb[row - lo] = c.diagonal * xx[row - lo];
  LF_PETSC(VecRestoreArrayRead(xbar, &xx));
  LF_PETSC(VecRestoreArray(b, &bb));
}

int solve_or_throw(const Model& m, KSP ksp, Vec b, Vec x, const std::string& what) {
  // A non-finite right-hand side (a NaN tangent, an overflow) would make the
  // Krylov solver fail with a reason that does not say where the NaN came from.
  const NonFiniteEntry bad_b = find_nonfinite(b);
  if (bad_b.found())
    throw std::runtime_error(what + ": the right-hand side is not finite (" + value_word(bad_b.value) + " at " +
                             dof_description(m, bad_b.row, DofMeaning::Force) + ")");
  LF_PETSC(KSPSolve(ksp, b, x));
  KSPConvergedReason reason;
  LF_PETSC(KSPGetConvergedReason(ksp, &reason));
  PetscInt its;
  LF_PETSC(KSPGetIterationNumber(ksp, &its));
  const NonFiniteEntry bad_x = find_nonfinite(x);
  const std::string where =
      bad_x.found() ? value_word(bad_x.value) + " at " + dof_description(m, bad_x.row, DofMeaning::Displacement) : "";
  if (reason <= 0)
    throw std::runtime_error(what + " did not converge (" + KSPConvergedReasons[reason] + " after " +
                             std::to_string(its) + " iterations)" +
                             (bad_x.found() ? "; the solution is not finite (" + where + ")" : ""));
  if (bad_x.found()) throw std::runtime_error(what + ": the solution is not finite (" + where + ")");
  return int(its);
}

PetscMat constrained_copy(Mat K, const Constraints& c) {
  PetscMat Kc;
  LF_PETSC(MatDuplicate(K, MAT_COPY_VALUES, Kc.out()));
  LF_PETSC(MatZeroRowsColumns(Kc, PetscInt(c.rows.size()), c.rows.data(), c.diagonal, nullptr, nullptr));
  return Kc;
}

namespace {
/// Per DOF component (u, v, w, φx, φy, φz), the mean |diagonal| of K over the
/// particle nodes (the control node left out). Collective.
std::array<double, kDofsPerNode> mean_diagonal(const Model& m, Vec d) {
  PetscInt lo = 0, hi = 0;
  LF_PETSC(VecGetOwnershipRange(d, &lo, &hi));
  const PetscInt control_lo = PetscInt(kDofsPerNode * m.control_node);
  std::array<double, kDofsPerNode> sum{}, mean{};
  const PetscScalar* a;
  LF_PETSC(VecGetArrayRead(d, &a));
  for (PetscInt i = lo; i < hi && i < control_lo; ++i) sum[i % kDofsPerNode] += std::abs(a[i - lo]);
  LF_PETSC(VecRestoreArrayRead(d, &a));
  MPI_Allreduce(sum.data(), mean.data(), kDofsPerNode, MPI_DOUBLE, MPI_SUM, m.comm);
  for (double& x : mean) x /= double(m.n_particle_nodes);
  return mean;
}

/// Per component, the scale it would have with the translations' stiffness:
/// their largest mean diagonal, times R² for the rotations.
std::array<double, kDofsPerNode> borrowed_scale(const Model& m, const std::array<double, kDofsPerNode>& mean) {
  const double r0 = m.first_radius, translation = std::max({mean[0], mean[1], mean[2]});
  std::array<double, kDofsPerNode> b{};
  for (int k = 0; k < kDofsPerNode; ++k) b[k] = (k < 3 ? 1.0 : r0 * r0) * translation;
  return b;
}

PetscVec diagonal_of(Mat K) {
  PetscVec d;
  LF_PETSC(MatCreateVecs(K, nullptr, d.out()));
  LF_PETSC(MatGetDiagonal(K, d));
  return d;
}
}  // namespace

std::vector<PetscInt> rows_without_stiffness(const Model& m, Mat K) {
  PetscVec d = diagonal_of(K);
  const std::array<double, kDofsPerNode> mean = mean_diagonal(m, d), borrowed = borrowed_scale(m, mean);
  PetscInt lo = 0, hi = 0;
  LF_PETSC(VecGetOwnershipRange(d, &lo, &hi));
  const PetscInt control_lo = PetscInt(kDofsPerNode * m.control_node);
  std::vector<PetscInt> rows;
  for (PetscInt i = lo; i < hi && i < control_lo; ++i)
    if (!(mean[i % kDofsPerNode] > kNegligibleStiffness * borrowed[i % kDofsPerNode])) rows.push_back(i);
  return rows;
}

double stiffness_unit(const Model& m, Mat K) {
  const std::array<double, kDofsPerNode> mean = mean_diagonal(m, diagonal_of(K));
  const double t = (mean[0] + mean[1] + mean[2]) / 3;
  if (!(t > 0) || !std::isfinite(t)) return 1.0;
  int e = 0;
  std::frexp(t, &e);
  return std::ldexp(1.0, e - 1);  // a power of two: dividing by it is exact
}

PetscVec stabilisation_shift(const Model& m, Mat K, const Constraints& c, double eps) {
  PetscVec d = diagonal_of(K);
  PetscInt lo = 0, hi = 0;
  LF_PETSC(VecGetOwnershipRange(d, &lo, &hi));
  const PetscInt control_lo = PetscInt(kDofsPerNode * m.control_node);
  std::array<double, kDofsPerNode> mean = mean_diagonal(m, d);
  // A component with no stiffness of its own (the rotations when k_S = 0) has
  // only rounding left on its diagonal, ~1e-32 of the translations' (the
  // normal of a link times its own branch, squared): a shift of ε times that
  // would amplify rounding by ~1e40. Such a component borrows the scale of the
  // translations, times the squared radius (a rotation's lever arm).
  const std::array<double, kDofsPerNode> borrowed = borrowed_scale(m, mean);
  for (int k = 0; k < kDofsPerNode; ++k)
    if (!(mean[k] > kNegligibleStiffness * borrowed[k])) mean[k] = borrowed[k] > 0 ? borrowed[k] : 1.0;
  {
    PetscScalar* a;
    LF_PETSC(VecGetArray(d, &a));
    for (PetscInt i = lo; i < hi; ++i) a[i - lo] = i < control_lo ? eps * mean[i % kDofsPerNode] : 0.0;
    for (PetscInt r : c.rows) a[r - lo] = 0.0;
    LF_PETSC(VecRestoreArray(d, &a));
  }
  return d;
}

PetscMat stabilised_copy(const Model& m, Mat K, Mat Kc, const Constraints& c, double eps) {
  PetscVec d = stabilisation_shift(m, K, c, eps);
  PetscMat P;
  LF_PETSC(MatDuplicate(Kc, MAT_COPY_VALUES, P.out()));
  LF_PETSC(MatDiagonalSet(P, d, ADD_VALUES));
  return P;
}

namespace {
/// Context of the operator made by unshifted_operator: it holds references to
/// P and the shift, and one work vector.
struct Unshifted {
  Mat P;
  Vec shift, work;
};

PetscErrorCode unshifted_mult(Mat A, Vec x, Vec y) {
  Unshifted* ctx = nullptr;
  PetscFunctionBeginUser;
  PetscCall(MatShellGetContext(A, &ctx));
  PetscCall(MatMult(ctx->P, x, y));
  PetscCall(VecPointwiseMult(ctx->work, ctx->shift, x));
  PetscCall(VecAXPY(y, -1.0, ctx->work));  // y = P x − diag(shift) x
  PetscFunctionReturn(0);
}

PetscErrorCode unshifted_destroy(Mat A) {
  Unshifted* ctx = nullptr;
  PetscFunctionBeginUser;
  PetscCall(MatShellGetContext(A, &ctx));
  PetscCall(MatDestroy(&ctx->P));
  PetscCall(VecDestroy(&ctx->shift));
  PetscCall(VecDestroy(&ctx->work));
  delete ctx;
  PetscFunctionReturn(0);
}
}  // namespace

PetscMat unshifted_operator(Mat P, Vec shift) {
  auto* ctx = new Unshifted{P, shift, nullptr};
  LF_PETSC(PetscObjectReference((PetscObject)P));
  LF_PETSC(PetscObjectReference((PetscObject)shift));
  LF_PETSC(VecDuplicate(shift, &ctx->work));
  PetscInt m, n, M, N, bs;
  LF_PETSC(MatGetLocalSize(P, &m, &n));
  LF_PETSC(MatGetSize(P, &M, &N));
  LF_PETSC(MatGetBlockSize(P, &bs));
  MPI_Comm comm;
  LF_PETSC(PetscObjectGetComm((PetscObject)P, &comm));
  PetscMat A;
  LF_PETSC(MatCreateShell(comm, m, n, M, N, ctx, A.out()));
  LF_PETSC(MatShellSetOperation(A, MATOP_MULT, (void (*)(void))unshifted_mult));
  LF_PETSC(MatShellSetOperation(A, MATOP_DESTROY, (void (*)(void))unshifted_destroy));
  LF_PETSC(MatSetBlockSize(A, bs));
  LF_PETSC(MatSetOption(A, MAT_SYMMETRIC, PETSC_TRUE));
  return A;
}

PetscNullSpace rigid_body_modes(const Model& m, Mat P) {
  std::array<PetscVec, 6> v;
  PetscInt lo = 0, hi = 0;
  LF_PETSC(MatGetOwnershipRange(P, &lo, &hi));
  const Vec3 centre = 0.5 * m.cell;
  for (int k = 0; k < 6; ++k) {
    LF_PETSC(MatCreateVecs(P, v[k].out(), nullptr));
    PetscScalar* a;
    LF_PETSC(VecGetArray(v[k], &a));
    for (PetscInt i = lo; i < hi; ++i) a[i - lo] = 0;
    for (Index n = lo / kDofsPerNode; n < hi / kDofsPerNode && n < m.n_particle_nodes; ++n) {
      PetscScalar* b = a + (kDofsPerNode * n - lo);
      if (k < 3) {
        b[k] = 1.0;
      } else {
        const Vec3 w = Vec3::Unit(k - 3);
        const Vec3 u = w.cross(m.x(n) - centre);
        b[0] = u.x(); b[1] = u.y(); b[2] = u.z();
        b[k] = 1.0;
      }
    }
    LF_PETSC(VecRestoreArray(v[k], &a));
  }
  Vec raw[6];
  for (int k = 0; k < 6; ++k) raw[k] = v[k];
  // MatNullSpaceCreate wants orthonormal vectors: modified Gram–Schmidt.
  for (int k = 0; k < 6; ++k) {
    for (int j = 0; j < k; ++j) {
      PetscScalar dot;
      LF_PETSC(VecDot(raw[k], raw[j], &dot));
      LF_PETSC(VecAXPY(raw[k], -dot, raw[j]));
    }
    LF_PETSC(VecNormalize(raw[k], nullptr));
  }
  PetscNullSpace nsp;
  LF_PETSC(MatNullSpaceCreate(m.comm, PETSC_FALSE, 6, raw, nsp.out()));
  return nsp;
}

void default_option(const std::string& prefix, const char* name, const char* value) {
  const std::string full = "-" + prefix + name;
  PetscBool set = PETSC_FALSE;
  LF_PETSC(PetscOptionsHasName(nullptr, nullptr, full.c_str(), &set));
  if (!set) LF_PETSC(PetscOptionsSetValue(nullptr, full.c_str(), value));
}

/// GAMG's coarsening for packings: graph threshold 0.01 (aggregates follow the
/// stiff links: fewer CG iterations) and the graph squared on the first two
/// levels (larger aggregates: cheaper Galerkin products); measured in
/// bench/RESULTS.md, "GAMG coarsening". Options the user gives win. Both are
/// read by KSPSetFromOptions, so they go into the options database before it.
void default_gamg_coarsening(const std::string& prefix) {
  default_option(prefix, "pc_gamg_threshold", "0.01");
  default_option(prefix, "pc_gamg_square_graph", "2");
}

/// GAMG's Chebyshev smoothers take λ_max of D⁻¹P from a Krylov estimate, 10
/// iterations by default; with soft shear (k_S/k_N ~ 1e-3) that underestimates
/// it beyond Chebyshev's safety factor and CG stops with DIVERGED_INDEFINITE_PC.
/// 50 iterations converge the estimate (bench/RESULTS.md, "GAMG at soft shear").
/// A value the user gives (-pc_gamg_esteig_ksp_max_it) wins.
void default_gamg_eigen_estimate(const std::string& prefix) {
  default_option(prefix, "pc_gamg_esteig_ksp_max_it", "50");
}

/// The options prefix of a KSP ("" when it has none).
static std::string prefix_of(KSP ksp) {
  const char* prefix = nullptr;
  LF_PETSC(KSPGetOptionsPrefix(ksp, &prefix));
  return prefix ? prefix : "";
}

PetscKSP make_linear_solver(const Model& m, Mat A, Mat P, std::string* description, double rtol) {
  PetscKSP ksp;
  LF_PETSC(KSPCreate(m.comm, ksp.out()));
  LF_PETSC(KSPSetOperators(ksp, A, P));
  LF_PETSC(KSPSetType(ksp, KSPCG));
  // Relative only: an absolute floor would end the solve at once for a cell
  // whose stiffness or area is tiny (k_N = 1e-300: ‖b‖ below any fixed atol).
  LF_PETSC(KSPSetTolerances(ksp, rtol, 0.0, PETSC_DEFAULT, 2000));
  // Converge on the true residual: the preconditioned one carries the
  // zero-energy-mode components amplified by 1/ε, which never decay and would
  // make CG iterate past convergence into a breakdown.
  LF_PETSC(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED));
  PC pc;
  LF_PETSC(KSPGetPC(ksp, &pc));
  // A 3D periodic packing has separators of O(N^{2/3}) particles, so a sparse
  // direct factorisation costs O(N²) and CG + GAMG wins from a few hundred
  // particles on (bench/RESULTS.md, "Elastic homogenization"). The direct solver
  // stays the default for the smallest cells, where it is the most robust.
  const bool direct = m.n_nodes() * kDofsPerNode <= 3000;
  if (direct) {
    LF_PETSC(PCSetType(pc, PCCHOLESKY));
#if defined(PETSC_HAVE_MUMPS)
    LF_PETSC(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
#endif
  } else {
    LF_PETSC(PCSetType(pc, PCGAMG));
  }
  // The near null space serves GAMG whether it is the default or chosen with -pc_type.
  PetscNullSpace nsp = rigid_body_modes(m, P);
  LF_PETSC(MatSetNearNullSpace(P, nsp));
  default_gamg_coarsening(prefix_of(ksp));  // whether GAMG is the default or chosen with -pc_type
  LF_PETSC(KSPSetFromOptions(ksp));
  // Read when the preconditioner is set up, so setting it now is in time.
  PetscBool is_gamg = PETSC_FALSE;
  LF_PETSC(PetscObjectTypeCompare((PetscObject)pc, PCGAMG, &is_gamg));
  if (is_gamg) default_gamg_eigen_estimate(prefix_of(ksp));
  if (description) {
    KSPType kt;
    PCType pt;
    LF_PETSC(KSPGetType(ksp, &kt));
    LF_PETSC(PCGetType(pc, &pt));
    *description = std::string(kt) + " + " + pt;
    MatSolverType st = nullptr;
    PetscBool is_factor = PETSC_FALSE;
    LF_PETSC(PetscObjectTypeCompareAny((PetscObject)pc, &is_factor, PCCHOLESKY, PCLU, PCICC, PCILU, ""));
    if (is_factor) {
      LF_PETSC(PCFactorGetMatSolverType(pc, &st));
      if (st) *description += std::string(" (") + st + ")";
    }
  }
  return ksp;
}

long count_zero_energy_modes(Mat Kc) {
#if defined(PETSC_HAVE_MUMPS)
  PetscMat F;
  LF_PETSC(MatGetFactor(Kc, MATSOLVERMUMPS, MAT_FACTOR_CHOLESKY, F.out()));
  LF_PETSC(MatMumpsSetIcntl(F, 24, 1));  // null pivot detection
  // A pivot below 1e-9·‖K‖ is a zero-energy mode: the rounding level of the
  // exact zeros is ~1e-16, the softest genuine mode of a jammed packing is far above.
  LF_PETSC(MatMumpsSetCntl(F, 3, 1e-9));
  MatFactorInfo info;
  LF_PETSC(MatFactorInfoInitialize(&info));
  LF_PETSC(MatCholeskyFactorSymbolic(F, Kc, nullptr, &info));
  LF_PETSC(MatCholeskyFactorNumeric(F, Kc, &info));
  PetscInt nnull = 0;
  LF_PETSC(MatMumpsGetInfog(F, 28, &nnull));
  return nnull;
#else
  (void)Kc;
  return -1;
#endif
}

std::vector<Index> mechanism_particles(const Model& m, KSP ksp, const Constraints& c, size_t max_count) {
  Mat A;
  LF_PETSC(KSPGetOperators(ksp, &A, nullptr));
  PetscVec r, z;
  LF_PETSC(MatCreateVecs(A, r.out(), z.out()));
  PetscRandom rnd;
  LF_PETSC(PetscRandomCreate(m.comm, &rnd));
  LF_PETSC(PetscRandomSetSeed(rnd, 12345));
  LF_PETSC(PetscRandomSeed(rnd));
  LF_PETSC(VecSetRandom(r, rnd));
  LF_PETSC(PetscRandomDestroy(&rnd));
  zero_prescribed_rows(r, c);
  PetscInt lo, hi;
  LF_PETSC(VecGetOwnershipRange(r, &lo, &hi));
  {
    PetscScalar* a;
    LF_PETSC(VecGetArray(r, &a));
    for (PetscInt i = std::max<PetscInt>(lo, PetscInt(kDofsPerNode * m.control_node)); i < hi; ++i) a[i - lo] = 0;
    LF_PETSC(VecRestoreArray(r, &a));
  }
  PC pc;
  LF_PETSC(KSPGetPC(ksp, &pc));
  LF_PETSC(PCApply(pc, r, z));
  PetscReal zmax = 0;
  LF_PETSC(VecNorm(z, NORM_INFINITY, &zmax));
  // A regular component is O(1/λ_min) ≪ 1/ε; a mode's is O(1/ε): a gap of
  // several orders of magnitude, so the threshold is not delicate.
  std::vector<long> mine;
  const PetscScalar* a;
  LF_PETSC(VecGetArrayRead(z, &a));
  for (Index n = lo / kDofsPerNode; n < hi / kDofsPerNode && n < m.n_particle_nodes; ++n) {
    double big = 0;
    for (int k = 0; k < kDofsPerNode; ++k) big = std::max(big, std::abs(a[kDofsPerNode * n + k - lo]));
    if (big > 1e-3 * zmax) mine.push_back(long(m.particle(n)));
  }
  LF_PETSC(VecRestoreArrayRead(z, &a));
  int n_mine = int(mine.size()), size = 1;
  MPI_Comm_size(m.comm, &size);
  std::vector<int> counts(size), displs(size, 0);
  MPI_Allgather(&n_mine, 1, MPI_INT, counts.data(), 1, MPI_INT, m.comm);
  for (int r2 = 1; r2 < size; ++r2) displs[r2] = displs[r2 - 1] + counts[r2 - 1];
  std::vector<long> all(displs.back() + counts.back());
  MPI_Allgatherv(mine.data(), n_mine, MPI_LONG, all.data(), counts.data(), displs.data(), MPI_LONG, m.comm);
  std::sort(all.begin(), all.end());
  if (all.size() > max_count) all.resize(max_count);
  return std::vector<Index>(all.begin(), all.end());
}

double stabilization_from_options() {
  return read_option(opts::stabilization);
}

}  // namespace linkfem
