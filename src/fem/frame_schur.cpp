#include "fem/frame_schur.hpp"

#include <mpi.h>

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "fem/petsc_handles.hpp"

namespace linkfem {

namespace {

struct FrameSchur {
  PetscIS particles, frame;
  PetscNullSpace near_null;
  std::string prefix;
  PetscMat A, B, D, C;
  PetscKSP inner;
  std::vector<PetscVec> W;  // M⁻¹ B, one vector (particle layout) per frame column
  std::vector<Vec> W_raw;   // the same, as PETSc takes them (VecMAXPY)
  std::vector<PetscScalar> minus_s;  // apply(): −s, one per frame column
  PetscVec frame_work;      // frame layout: D y
  Eigen::MatrixXd S;
  Eigen::FullPivLU<Eigen::MatrixXd> S_lu;
  PetscInt m = 0;
  int owner = 0;  // the rank holding the frame rows
};

// The m frame entries of v (frame layout) on every rank.
PetscErrorCode broadcast_frame(const FrameSchur& fs, Vec v, Eigen::VectorXd* out) {
  PetscFunctionBeginUser;
  out->setZero(fs.m);
  int rank = 0;
  MPI_Comm comm;
  PetscCall(PetscObjectGetComm((PetscObject)v, &comm));
  MPI_Comm_rank(comm, &rank);
  if (rank == fs.owner) {
    const PetscScalar* a;
    PetscCall(VecGetArrayRead(v, &a));
    for (PetscInt i = 0; i < fs.m; ++i) (*out)[i] = a[i];
    PetscCall(VecRestoreArrayRead(v, &a));
  }
  MPI_Bcast(out->data(), int(fs.m), MPI_DOUBLE, fs.owner, comm);
  PetscFunctionReturn(0);
}

PetscErrorCode set_up(PC pc) {
  PetscFunctionBeginUser;
  FrameSchur* fs;
  PetscCall(PCShellGetContext(pc, &fs));
  Mat P;
  PetscCall(PCGetOperators(pc, nullptr, &P));
  // P keeps its nonzero pattern between set-ups, so the blocks are refilled in place.
  const MatReuse reuse = fs->A ? MAT_REUSE_MATRIX : MAT_INITIAL_MATRIX;
  Mat A = fs->A, B = fs->B, D = fs->D, C = fs->C;
  PetscCall(MatCreateSubMatrix(P, fs->particles, fs->particles, reuse, &A));
  PetscCall(MatCreateSubMatrix(P, fs->particles, fs->frame, reuse, &B));
  PetscCall(MatCreateSubMatrix(P, fs->frame, fs->particles, reuse, &D));
  PetscCall(MatCreateSubMatrix(P, fs->frame, fs->frame, reuse, &C));
  if (reuse == MAT_INITIAL_MATRIX) {
    *fs->A.out() = A, *fs->B.out() = B, *fs->D.out() = D, *fs->C.out() = C;
    if (fs->near_null) PetscCall(MatSetNearNullSpace(A, fs->near_null));
    PetscCall(MatGetSize(C, &fs->m, nullptr));
    MPI_Comm comm;
    PetscCall(PetscObjectGetComm((PetscObject)pc, &comm));
    PetscCall(KSPCreate(comm, fs->inner.out()));
    PetscCall(KSPSetOptionsPrefix(fs->inner, fs->prefix.c_str()));
    PetscCall(KSPSetType(fs->inner, KSPPREONLY));
    PC inner_pc;
    PetscCall(KSPGetPC(fs->inner, &inner_pc));
    PetscCall(PCSetType(inner_pc, PCGAMG));
    PetscCall(KSPSetFromOptions(fs->inner));
    fs->W.resize(size_t(fs->m));
    for (auto& w : fs->W) PetscCall(MatCreateVecs(A, w.out(), nullptr));
    for (auto& w : fs->W) fs->W_raw.push_back(w);
    fs->minus_s.resize(size_t(fs->m));
    PetscCall(MatCreateVecs(C, nullptr, fs->frame_work.out()));
  }
  PetscCall(KSPSetOperators(fs->inner, A, A));
  PetscCall(KSPSetUp(fs->inner));

  // W = M⁻¹ B and S = C − D W, column by column; S on every rank.
  fs->S.setZero(fs->m, fs->m);
  PetscVec b;
  PetscCall(MatCreateVecs(A, nullptr, b.out()));
  Eigen::VectorXd col;
  for (PetscInt j = 0; j < fs->m; ++j) {
    PetscCall(MatGetColumnVector(B, b, j));
    PetscCall(KSPSolve(fs->inner, b, fs->W[size_t(j)]));
    PetscCall(MatMult(D, fs->W[size_t(j)], fs->frame_work));
    PetscCall(broadcast_frame(*fs, fs->frame_work, &col));
    fs->S.col(j) = -col;
  }
  int rank = 0;
  MPI_Comm comm;
  PetscCall(PetscObjectGetComm((PetscObject)pc, &comm));
  MPI_Comm_rank(comm, &rank);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(fs->m, fs->m);
  if (rank == fs->owner) {
    std::vector<PetscInt> idx(size_t(fs->m));
    for (PetscInt i = 0; i < fs->m; ++i) idx[size_t(i)] = i;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows(fs->m, fs->m);
    PetscCall(MatGetValues(C, fs->m, idx.data(), fs->m, idx.data(), rows.data()));
    c = rows;
  }
  MPI_Bcast(c.data(), int(c.size()), MPI_DOUBLE, fs->owner, comm);
  fs->S += c;
  fs->S_lu.compute(fs->S);
  PetscCheck(fs->S_lu.isInvertible(), comm, PETSC_ERR_MAT_LU_ZRPVT,
             "the Schur complement of the frame strains is singular (rank %d of %d)", int(fs->S_lu.rank()),
             int(fs->m));
  PetscFunctionReturn(0);
}

PetscErrorCode apply(PC pc, Vec r, Vec z) {
  PetscFunctionBeginUser;
  FrameSchur* fs;
  PetscCall(PCShellGetContext(pc, &fs));
  Vec ra, za, rc, zc;
  PetscCall(VecGetSubVector(r, fs->particles, &ra));
  PetscCall(VecGetSubVector(z, fs->particles, &za));
  PetscCall(KSPSolve(fs->inner, ra, za));  // y = M⁻¹ r_A
  PetscCall(VecRestoreSubVector(r, fs->particles, &ra));
  // r_C − D y (frame layout), then on every rank.
  PetscCall(MatMult(fs->D, za, fs->frame_work));
  PetscCall(VecGetSubVector(r, fs->frame, &rc));
  PetscCall(VecAYPX(fs->frame_work, -1.0, rc));
  PetscCall(VecRestoreSubVector(r, fs->frame, &rc));
  Eigen::VectorXd g;
  PetscCall(broadcast_frame(*fs, fs->frame_work, &g));
  const Eigen::VectorXd s = fs->S_lu.solve(g);
  for (PetscInt j = 0; j < fs->m; ++j) fs->minus_s[size_t(j)] = -s[j];
  PetscCall(VecMAXPY(za, fs->m, fs->minus_s.data(), fs->W_raw.data()));  // y − W s
  PetscCall(VecRestoreSubVector(z, fs->particles, &za));
  PetscCall(VecGetSubVector(z, fs->frame, &zc));
  PetscInt n = 0;
  PetscCall(VecGetLocalSize(zc, &n));
  if (n > 0) {
    PetscScalar* a;
    PetscCall(VecGetArray(zc, &a));
    for (PetscInt i = 0; i < n; ++i) a[i] = s[i];
    PetscCall(VecRestoreArray(zc, &a));
  }
  PetscCall(VecRestoreSubVector(z, fs->frame, &zc));
  PetscFunctionReturn(0);
}

PetscErrorCode view(PC pc, PetscViewer viewer) {
  PetscFunctionBeginUser;
  FrameSchur* fs;
  PetscCall(PCShellGetContext(pc, &fs));
  PetscCall(PetscViewerASCIIPrintf(viewer, "  exact Schur complement of the %d frame rows; particle block:\n",
                                   int(fs->m)));
  if (fs->inner) {
    PetscCall(PetscViewerASCIIPushTab(viewer));
    PetscCall(KSPView(fs->inner, viewer));
    PetscCall(PetscViewerASCIIPopTab(viewer));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode destroy(PC pc) {
  PetscFunctionBeginUser;
  FrameSchur* fs;
  PetscCall(PCShellGetContext(pc, &fs));
  delete fs;
  PetscFunctionReturn(0);
}

}  // namespace

void use_frame_schur_preconditioner(PC pc, IS particles, IS frame, MatNullSpace near_null,
                                    const std::string& inner_prefix) {
  auto fs = std::make_unique<FrameSchur>();
  LF_PETSC(PetscObjectReference((PetscObject)particles));
  *fs->particles.out() = particles;
  LF_PETSC(PetscObjectReference((PetscObject)frame));
  *fs->frame.out() = frame;
  if (near_null) {
    LF_PETSC(PetscObjectReference((PetscObject)near_null));
    *fs->near_null.out() = near_null;
  }
  fs->prefix = inner_prefix;
  MPI_Comm comm;
  LF_PETSC(PetscObjectGetComm((PetscObject)pc, &comm));
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  PetscInt local = 0;
  LF_PETSC(ISGetLocalSize(frame, &local));
  int owner = local > 0 ? rank : -1;
  MPI_Allreduce(MPI_IN_PLACE, &owner, 1, MPI_INT, MPI_MAX, comm);
  fs->owner = owner < 0 ? 0 : owner;
  LF_PETSC(PCSetType(pc, PCSHELL));
  LF_PETSC(PCShellSetName(pc, kFrameSchurName));
  LF_PETSC(PCShellSetSetUp(pc, set_up));
  LF_PETSC(PCShellSetApply(pc, apply));
  LF_PETSC(PCShellSetView(pc, view));
  LF_PETSC(PCShellSetDestroy(pc, destroy));
  LF_PETSC(PCShellSetContext(pc, fs.release()));
}

}  // namespace linkfem
