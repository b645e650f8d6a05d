// The mixed-control system of the quasi-static analysis (quasistatic.hpp):
// the map M = blockdiag(I, R) of the load frame, the residual Mᵀ f_int(M x)
// with the prescribed rows and the dissipation constraint row, its Jacobian,
// and the convergence test that holds the free frame stresses at zero.
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/quasistatic.hpp"
#include "fem/linear_solver.hpp"
#include "fem/nonfinite.hpp"

namespace linkfem {

namespace {

/// A state the residual cannot be evaluated at (or evaluates to NaN/inf): the
/// callback marks a domain error, SNES stops the attempt, the driver cuts.
struct OutsideDomain : std::domain_error {
  using std::domain_error::domain_error;
};

}  // namespace

void QuasiStaticSolver::build_frame_map() {
  // M = blockdiag(I, R): identity except the 6×6 control block (kept dense in
  // the pattern so that every frame fits the same structure); set_frame() fills R.
  PetscInt lo, hi, N;
  LF_PETSC(MatGetOwnershipRange(Kg_, &lo, &hi));
  LF_PETSC(MatGetSize(Kg_, &N, nullptr));
  // Block size 6 (one node): the products below inherit it, and GAMG, when
  // chosen with -pc_type gamg, aggregates nodes instead of single DOFs.
  LF_PETSC(MatCreate(model_.comm, M_.out()));
  LF_PETSC(MatSetSizes(M_, hi - lo, hi - lo, N, N));
  LF_PETSC(MatSetBlockSize(M_, kDofsPerNode));
  LF_PETSC(MatSetType(M_, MATAIJ));
  LF_PETSC(MatSeqAIJSetPreallocation(M_, 6, nullptr));
  LF_PETSC(MatMPIAIJSetPreallocation(M_, 6, nullptr, 6, nullptr));
  LF_PETSC(MatSetOption(M_, MAT_IGNORE_ZERO_ENTRIES, PETSC_FALSE));
  for (PetscInt r = lo; r < hi; ++r)
    if (r < e0_) LF_PETSC(MatSetValue(M_, r, r, 1.0, INSERT_VALUES));
  if (e0_ >= lo && e0_ < hi) {
    PetscInt idx[6];
    double one[36];
    for (int i = 0; i < 6; ++i) idx[i] = e0_ + i;
    for (int i = 0; i < 36; ++i) one[i] = (i % 7 == 0) ? 1.0 : 0.0;
    LF_PETSC(MatSetValues(M_, 6, idx, 6, idx, one, INSERT_VALUES));
  }
  LF_PETSC(MatAssemblyBegin(M_, MAT_FINAL_ASSEMBLY));
  LF_PETSC(MatAssemblyEnd(M_, MAT_FINAL_ASSEMBLY));
}

Vec6 QuasiStaticSolver::control_values(Vec v) const {
  Vec6 e = Vec6::Zero();
  if (model_.rank() == control_owner_) {
    PetscInt idx[6];
    for (int i = 0; i < 6; ++i) idx[i] = e0_ + i;
    LF_PETSC(VecGetValues(v, 6, idx, e.data()));
  }
  MPI_Bcast(e.data(), 6, MPI_DOUBLE, control_owner_, model_.comm);
  return e;
}

void QuasiStaticSolver::set_control_values(Vec v, const Vec6& e, const std::vector<int>& which) {
  if (model_.rank() == control_owner_) {
    PetscScalar* a;
    PetscInt lo;
    LF_PETSC(VecGetOwnershipRange(v, &lo, nullptr));
    LF_PETSC(VecGetArray(v, &a));
    for (int i : which) a[e0_ + i - lo] = e[i];
    LF_PETSC(VecRestoreArray(v, &a));
  }
}

void QuasiStaticSolver::set_frame(const LoadFrame& f) {
  frame_ = f;
  if (model_.rank() == control_owner_) {
    PetscInt idx[6];
    for (int i = 0; i < 6; ++i) idx[i] = e0_ + i;
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> R = f.R;
    LF_PETSC(MatSetValues(M_, 6, idx, 6, idx, R.data(), INSERT_VALUES));
  }
  LF_PETSC(MatAssemblyBegin(M_, MAT_FINAL_ASSEMBLY));
  LF_PETSC(MatAssemblyEnd(M_, MAT_FINAL_ASSEMBLY));
  assembler_->set_control_map(f.R);
  // Prescribed rows: the pinned translations and the driven frame strain(s).
  std::vector<int> driven;
  if (f.driven < 0) driven = {0, 1, 2, 3, 4, 5};
  else driven = {f.driven};
  rows_ = make_constraints(model_, driven, Kg_).rows;
  // The frame variables of the current state: ε' = R⁻¹ E.
  const Vec6 E = control_values(u_);
  const Vec6 eps = f.R.fullPivLu().solve(E);
  LF_PETSC(VecCopy(u_, xc_));
  set_control_values(xc_, eps, {0, 1, 2, 3, 4, 5});
}

void QuasiStaticSolver::residual(Vec x, Vec F) {
  // A non-finite iterate (a NaN Newton update) is caught before any material
  // sees it: a return mapping fed NaN need not even terminate.
  if (const NonFiniteEntry bad = find_nonfinite(x); bad.found())
    throw OutsideDomain("the solution (after the Newton update) is " +
                        value_word(bad.value) + " at " + dof_description(model_, bad.row, DofMeaning::Displacement) +
                        (bad.row / kDofsPerNode == model_.control_node ? " (load frame)" : ""));
  LF_PETSC(MatMult(M_, x, work_));
  const double t0 = MPI_Wtime();
  const bool admissible = assembler_->assemble(work_, fint_, nullptr, evaluation());
  work_stats_.assembly_s += MPI_Wtime() - t0;
  if (!admissible) throw OutsideDomain("a link material reported an inadmissible state");
  LF_PETSC(MatMultTranspose(M_, fint_, F));
  PetscScalar* f;
  const PetscScalar *xa, *xb;
  PetscInt lo;
  LF_PETSC(VecGetOwnershipRange(F, &lo, nullptr));
  LF_PETSC(VecGetArray(F, &f));
  LF_PETSC(VecGetArrayRead(x, &xa));
  LF_PETSC(VecGetArrayRead(xbar_, &xb));
  for (PetscInt r : rows_) f[r - lo] = diag_ * (xa[r - lo] - xb[r - lo]);
  if (dissipation_ && model_.rank() == control_owner_) {
    // Energy released in the step, per volume (secant unloading to the origin):
    // ½(S_n Δε − ε_n ΔS), with S = (Mᵀ f_int)_k / V the frame stress at x.
    const PetscInt k = e0_ + frame_.driven;
    const double S = f[k - lo] / model_.volume, eps = xa[k - lo];
    f[k - lo] = dis_scale_ * (0.5 * (dis_S_ * (eps - dis_eps_) - dis_eps_ * (S - dis_S_)) - dis_tau_);
  }
  LF_PETSC(VecRestoreArrayRead(xbar_, &xb));
  LF_PETSC(VecRestoreArrayRead(x, &xa));
  LF_PETSC(VecRestoreArray(F, &f));
  const std::string bad = nonfinite_residual(x, F);
  if (!bad.empty()) throw OutsideDomain(bad);
}

std::string QuasiStaticSolver::nonfinite_residual(Vec x, Vec F) {
  const NonFiniteEntry bad = find_nonfinite(F);
  if (!bad.found()) return "";
  // Name the source when it is a link (the usual one: a material's stress);
  // otherwise the residual row.
  const std::string link = nonfinite_link_stress(*assembler_, work_);
  if (!link.empty()) return "the residual is not finite: link stress of " + link;
  return "the residual is " + value_word(bad.value) + " at " + dof_description(model_, bad.row, DofMeaning::Force) +
         (bad.row / kDofsPerNode == model_.control_node ? " (load frame)" : "");
}

void QuasiStaticSolver::jacobian(Vec x, Mat J, Mat P) {
  LF_PETSC(MatMult(M_, x, work_));
  const double t0 = MPI_Wtime();
  assembler_->assemble(work_, nullptr, Kr_, evaluation());  // Mᵀ K M (set_frame())
  LF_PETSC(MatCopy(Kr_, J, SAME_NONZERO_PATTERN));
  LF_PETSC(MatZeroRowsColumns(J, PetscInt(rows_.size()), rows_.data(), diag_, nullptr, nullptr));
  if (dissipation_) {
    // Row k: the gradient of the constraint, −½ ε_n (row k of Mᵀ K M)/V + ½ S_n e_k.
    if (model_.rank() == control_owner_) {
      const PetscInt k = e0_ + frame_.driven;
      PetscInt nc;
      const PetscInt* cols;
      const PetscScalar* vals;
      LF_PETSC(MatGetRow(Kr_, k, &nc, &cols, &vals));
      std::vector<PetscInt> c(cols, cols + nc);
      std::vector<PetscScalar> g(nc);
      for (PetscInt i = 0; i < nc; ++i) {
        const bool pinned = std::find(rows_.begin(), rows_.end(), c[i]) != rows_.end();
        g[i] = pinned ? 0.0 : dis_scale_ * (-0.5 * dis_eps_ * vals[i] / model_.volume + (c[i] == k ? 0.5 * dis_S_ : 0.0));
      }
      LF_PETSC(MatRestoreRow(Kr_, k, &nc, &cols, &vals));
      LF_PETSC(MatSetValues(J, 1, &k, PetscInt(c.size()), c.data(), g.data(), INSERT_VALUES));
    }
    LF_PETSC(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
    LF_PETSC(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  }
  work_stats_.assembly_s += MPI_Wtime() - t0;
  if (P != J) refresh_preconditioner(J, P);
}

double QuasiStaticSolver::free_stress_residual(Vec F) const {
  double worst = 0;
  if (model_.rank() == control_owner_) {
    const PetscScalar* f;
    PetscInt lo;
    LF_PETSC(VecGetOwnershipRange(F, &lo, nullptr));
    LF_PETSC(VecGetArrayRead(F, &f));
    for (int i = 0; i < 6; ++i) {
      const PetscInt row = e0_ + i;
      const bool prescribed = std::find(rows_.begin(), rows_.end(), row) != rows_.end();
      const bool constraint = dissipation_ && i == frame_.driven;
      if (!prescribed && !constraint) worst = std::max(worst, std::abs(f[row - lo]));
    }
    LF_PETSC(VecRestoreArrayRead(F, &f));
  }
  MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, model_.comm);
  return worst;
}

PetscErrorCode QuasiStaticSolver::converged(SNES snes, PetscInt it, PetscReal xnorm, PetscReal snorm,
                                            PetscReal fnorm, SNESConvergedReason* reason, void* ctx) {
  auto* self = static_cast<QuasiStaticSolver*>(ctx);
  PetscCall(SNESConvergedDefault(snes, it, xnorm, snorm, fnorm, reason, nullptr));
  if (*reason <= 0 || self->free_tolerance_ <= 0) return 0;
  Vec F;
  PetscCall(SNESGetFunction(snes, &F, nullptr, nullptr));
  try {
    if (self->free_stress_residual(F) <= self->free_tolerance_) return 0;
  } catch (const std::exception& e) {
    SETERRQ(self->model_.comm, PETSC_ERR_LIB, "%s", e.what());
  }
  PetscInt max_it = 0;
  PetscCall(SNESGetTolerances(snes, nullptr, nullptr, nullptr, &max_it, nullptr));
  *reason = it >= max_it ? SNES_DIVERGED_MAX_IT : SNES_CONVERGED_ITERATING;
  return 0;
}

PetscErrorCode QuasiStaticSolver::form_function(SNES snes, Vec x, Vec F, void* ctx) {
  auto* self = static_cast<QuasiStaticSolver*>(ctx);
  try {
    self->residual(x, F);
  } catch (const OutsideDomain& e) {
    // Every rank gets here together: the checks behind OutsideDomain agree
    // across ranks. SNES ends the attempt (SNES_DIVERGED_FUNCTION_DOMAIN).
    self->fault_ = e.what();
    PetscCall(SNESSetFunctionDomainError(snes));
  } catch (const std::exception& e) {
    self->thrown_ = std::current_exception();
    SETERRQ(self->model_.comm, PETSC_ERR_LIB, "%s", e.what());
  }
  return 0;
}

PetscErrorCode QuasiStaticSolver::form_jacobian(SNES snes, Vec x, Mat J, Mat P, void* ctx) {
  auto* self = static_cast<QuasiStaticSolver*>(ctx);
  try {
    self->jacobian(x, J, P);
    // A NaN tangent would only show as a failed factorisation; say where it is.
    if (const NonFiniteEntry bad = find_nonfinite(J); bad.found()) {
      self->fault_ = "the tangent (Jacobian) holds " +
                     value_word(bad.value) + " in the row of " +
                     dof_description(self->model_, bad.row, DofMeaning::Force) +
                     " (a link material returned a non-finite tangent)";
      PetscCall(SNESSetJacobianDomainError(snes));
    }
  } catch (const std::exception& e) {
    self->thrown_ = std::current_exception();
    SETERRQ(self->model_.comm, PETSC_ERR_LIB, "%s", e.what());
  }
  return 0;
}

}  // namespace linkfem
