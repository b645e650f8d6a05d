// The frame Schur complement preconditioner (src/fem/frame_schur.hpp) on a
// small system shaped like a periodic cell's: a sparse particle block A and six
// frame rows coupled to every particle. Checked against the definition: with an
// exact particle solve (LU) it is P⁻¹ (P z = r to round-off, also for a
// nonsymmetric P); with the default GAMG cycle it is a symmetric operator, so
// CG may use it, and CG with it solves P x = b to the LU solution.
#include <gtest/gtest.h>
#include <petscksp.h>

#include <cmath>
#include <random>

#include "fem/frame_schur.hpp"
#include "fem/petsc_handles.hpp"
#include "petsc_test_main.hpp"

using namespace linkfem;

namespace {

constexpr PetscInt kChain = 40, kFrame = 6, kN = kChain + kFrame;

// A: a 1D chain Laplacian + 1 on the diagonal (SPD, sparse); B: dense random
// columns; C: diagonally dominant. skew ≠ 0 makes D ≠ Bᵀ.
PetscMat make_matrix(double skew) {
  PetscMat P;
  LF_PETSC(MatCreateSeqAIJ(PETSC_COMM_SELF, kN, kN, kN, nullptr, P.out()));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (PetscInt i = 0; i < kChain; ++i) {
    LF_PETSC(MatSetValue(P, i, i, 3.0, INSERT_VALUES));
    if (i > 0) LF_PETSC(MatSetValue(P, i, i - 1, -1.0, INSERT_VALUES));
    if (i + 1 < kChain) LF_PETSC(MatSetValue(P, i, i + 1, -1.0, INSERT_VALUES));
  }
  for (PetscInt j = 0; j < kFrame; ++j) {
    for (PetscInt i = 0; i < kChain; ++i) {
      const double b = u(rng);
      LF_PETSC(MatSetValue(P, i, kChain + j, b, INSERT_VALUES));
      LF_PETSC(MatSetValue(P, kChain + j, i, b + skew * u(rng), INSERT_VALUES));
    }
    for (PetscInt k = 0; k < kFrame; ++k)
      LF_PETSC(MatSetValue(P, kChain + j, kChain + k, j == k ? 5.0 : 0.2, INSERT_VALUES));
  }
  LF_PETSC(MatAssemblyBegin(P, MAT_FINAL_ASSEMBLY));
  LF_PETSC(MatAssemblyEnd(P, MAT_FINAL_ASSEMBLY));
  return P;
}

PetscKSP make_shell_ksp(Mat P, const std::string& prefix) {
  PetscIS particles, frame;
  LF_PETSC(ISCreateStride(PETSC_COMM_SELF, kChain, 0, 1, particles.out()));
  LF_PETSC(ISCreateStride(PETSC_COMM_SELF, kFrame, kChain, 1, frame.out()));
  PetscKSP ksp;
  LF_PETSC(KSPCreate(PETSC_COMM_SELF, ksp.out()));
  LF_PETSC(KSPSetOperators(ksp, P, P));
  PC pc;
  LF_PETSC(KSPGetPC(ksp, &pc));
  use_frame_schur_preconditioner(pc, particles, frame, nullptr, prefix);
  LF_PETSC(KSPSetUp(ksp));
  return ksp;
}

PetscVec random_vector(unsigned seed) {
  PetscVec v;
  LF_PETSC(VecCreateSeq(PETSC_COMM_SELF, kN, v.out()));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (PetscInt i = 0; i < kN; ++i) LF_PETSC(VecSetValue(v, i, u(rng), INSERT_VALUES));
  LF_PETSC(VecAssemblyBegin(v));
  LF_PETSC(VecAssemblyEnd(v));
  return v;
}

// ‖P·PCApply(r) − r‖ / ‖r‖.
double inverse_defect(double skew) {
  PetscMat P = make_matrix(skew);
  PetscOptionsSetValue(nullptr, "-schur_test_lu_pc_type", "lu");
  PetscKSP ksp = make_shell_ksp(P, "schur_test_lu_");
  PC pc;
  LF_PETSC(KSPGetPC(ksp, &pc));
  PetscVec r = random_vector(1), z, Pz;
  LF_PETSC(VecDuplicate(r, z.out()));
  LF_PETSC(VecDuplicate(r, Pz.out()));
  LF_PETSC(PCApply(pc, r, z));
  LF_PETSC(MatMult(P, z, Pz));
  LF_PETSC(VecAXPY(Pz, -1.0, r));
  double d, n;
  LF_PETSC(VecNorm(Pz, NORM_2, &d));
  LF_PETSC(VecNorm(r, NORM_2, &n));
  return d / n;
}

}  // namespace

TEST(FrameSchur, ExactParticleSolveGivesTheInverse) {
  EXPECT_LT(inverse_defect(0.0), 1e-13);
}

TEST(FrameSchur, ExactForANonsymmetricMatrixToo) {
  EXPECT_LT(inverse_defect(1.0), 1e-13);
}

TEST(FrameSchur, WithGamgSymmetricAndCgSolves) {
  PetscMat P = make_matrix(0.0);
  PetscKSP ksp = make_shell_ksp(P, "schur_test_gamg_");
  PC pc;
  LF_PETSC(KSPGetPC(ksp, &pc));
  // ⟨a, M b⟩ = ⟨M a, b⟩ for the preconditioner M.
  PetscVec a = random_vector(2), b = random_vector(3), Ma, Mb;
  LF_PETSC(VecDuplicate(a, Ma.out()));
  LF_PETSC(VecDuplicate(a, Mb.out()));
  LF_PETSC(PCApply(pc, a, Ma));
  LF_PETSC(PCApply(pc, b, Mb));
  double aMb, Mab;
  LF_PETSC(VecDot(a, Mb, &aMb));
  LF_PETSC(VecDot(Ma, b, &Mab));
  EXPECT_NEAR(aMb, Mab, 1e-12 * std::abs(aMb));

  // CG with it against a direct solve.
  LF_PETSC(KSPSetType(ksp, KSPCG));
  LF_PETSC(KSPSetTolerances(ksp, 1e-12, 0.0, PETSC_DEFAULT, 200));
  PetscVec x, y;
  LF_PETSC(VecDuplicate(a, x.out()));
  LF_PETSC(VecDuplicate(a, y.out()));
  LF_PETSC(KSPSolve(ksp, a, x));
  KSPConvergedReason reason;
  LF_PETSC(KSPGetConvergedReason(ksp, &reason));
  EXPECT_GT(reason, 0);
  PetscKSP lu;
  LF_PETSC(KSPCreate(PETSC_COMM_SELF, lu.out()));
  LF_PETSC(KSPSetOperators(lu, P, P));
  LF_PETSC(KSPSetType(lu, KSPPREONLY));
  PC lpc;
  LF_PETSC(KSPGetPC(lu, &lpc));
  LF_PETSC(PCSetType(lpc, PCLU));
  LF_PETSC(KSPSolve(lu, a, y));
  LF_PETSC(VecAXPY(x, -1.0, y));
  double e, n;
  LF_PETSC(VecNorm(x, NORM_2, &e));
  LF_PETSC(VecNorm(y, NORM_2, &n));
  EXPECT_LT(e / n, 1e-9);
}
