// The reassembled (coordinate-form) matrix of the assembler against the one
// assembled entry by entry through MatSetValuesBlocked: the same entries, for
// both couplings, at a displaced state with damaged links, and a second
// assembly replaces the first instead of adding to it.
#include <gtest/gtest.h>
#include <petscmat.h>

#include <cmath>
#include <string>

#include "fem/assembler.hpp"
#include "fem/history.hpp"
#include "cell_fixtures.hpp"
#include "materials/link_damage_plastic.hpp"
#include "model/build_model.hpp"
#include "packing/packing_io.hpp"
#include "petsc_test_main.hpp"

using namespace linkfem;

namespace {

const std::string kPacking = std::string(LINKFEM_TEST_DATA) + "/yade_N100_s1.txt";

/// max |A − B| / max |B| over the entries.
double relative_difference(Mat A, Mat B) {
  PetscMat D;
  LF_PETSC(MatDuplicate(A, MAT_COPY_VALUES, D.out()));
  LF_PETSC(MatAXPY(D, -1.0, B, DIFFERENT_NONZERO_PATTERN));
  PetscReal nd = 0, nb = 0;
  LF_PETSC(MatNorm(D, NORM_MAX, &nd));
  LF_PETSC(MatNorm(B, NORM_MAX, &nb));
  return nd / nb;
}

Model damage_model() {
  ModelInput in = test::make_input(read_packing(kPacking), 1.05, 1.0, 0.25, "quasistatic");
  in.materials[1].material = std::make_shared<LinkDamagePlastic>(LinkDamagePlastic::Params{1.0, 0.25, 1e-4, 5e-4, 2e-4, 0.0});
  return build_model(in, PETSC_COMM_WORLD);
}

}  // namespace

TEST(Assembler, ReassembledMatrixEqualsTheEntryByEntryOne) {
  const Model m = damage_model();
  HistoryStore history(m);
  PetscVec u = Assembler(m, history).create_vector();
  PetscRandom rnd;
  LF_PETSC(PetscRandomCreate(PETSC_COMM_WORLD, &rnd));
  LF_PETSC(PetscRandomSetInterval(rnd, -1e-3, 1e-3));
  LF_PETSC(VecSetRandom(u, rnd));
  LF_PETSC(PetscRandomDestroy(&rnd));

  for (Coupling c : {Coupling::Full, Coupling::ParticlesOnly}) {
    HistoryStore h(m);
    Assembler fresh(m, h);
    PetscMat reference = fresh.create_matrix(c);
    PetscMat K = fresh.create_reassembled_matrix(c);
    // Twice: a second assembly must replace the values, not add to them.
    for (int pass = 0; pass < 2; ++pass)
      ASSERT_TRUE(fresh.assemble(u, nullptr, K, TangentKind::Consistent, c));
    ASSERT_TRUE(fresh.assemble(u, nullptr, reference, TangentKind::Consistent, c));
    EXPECT_LT(relative_difference(K, reference), 1e-15) << (c == Coupling::Full ? "full" : "particles only");
    MatInfo ik, ir;
    LF_PETSC(MatGetInfo(K, MAT_GLOBAL_SUM, &ik));
    LF_PETSC(MatGetInfo(reference, MAT_GLOBAL_SUM, &ir));
    EXPECT_EQ(ik.nz_used, ir.nz_used);
  }
}

TEST(Assembler, OneReassembledMatrixPerAssembler) {
  const Model m = damage_model();
  HistoryStore history(m);
  Assembler a(m, history);
  PetscMat K = a.create_reassembled_matrix();
  EXPECT_THROW(a.create_reassembled_matrix(), std::logic_error);
}

TEST(Assembler, ControlMapGivesTheProductWithTheFrameMap) {
  // Mᵀ K M with M = blockdiag(I, R), R a general (nonsymmetric) 6 × 6 map,
  // against PETSc's own triple product of the plain matrix with M.
  const Model m = damage_model();
  HistoryStore history(m);
  Assembler a(m, history);
  PetscVec u = a.create_vector();
  LF_PETSC(VecSet(u, 2e-4));
  Eigen::Matrix<double, 6, 6> R;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) R(i, j) = (i == j ? 1.0 : 0.0) + 0.1 * std::sin(1.0 + i + 7.0 * j);
  PetscMat K = a.create_matrix();
  PetscMat Kr = a.create_reassembled_matrix();
  a.set_control_map(R);
  ASSERT_TRUE(a.assemble(u, nullptr, K, TangentKind::Consistent));
  ASSERT_TRUE(a.assemble(u, nullptr, Kr, TangentKind::Consistent));

  PetscInt n = 0;
  LF_PETSC(MatGetSize(K, &n, nullptr));
  const PetscInt e0 = kDofsPerNode * PetscInt(m.control_node);
  PetscMat M;
  LF_PETSC(MatCreateSeqAIJ(PETSC_COMM_SELF, n, n, 6, nullptr, M.out()));
  for (PetscInt r = 0; r < e0; ++r) LF_PETSC(MatSetValue(M, r, r, 1.0, INSERT_VALUES));
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) LF_PETSC(MatSetValue(M, e0 + i, e0 + j, R(i, j), INSERT_VALUES));
  LF_PETSC(MatAssemblyBegin(M, MAT_FINAL_ASSEMBLY));
  LF_PETSC(MatAssemblyEnd(M, MAT_FINAL_ASSEMBLY));
  PetscMat product;
  LF_PETSC(MatPtAP(K, M, MAT_INITIAL_MATRIX, 1.0, product.out()));
  EXPECT_LT(relative_difference(Kr, product), 1e-14);
  EXPECT_GT(relative_difference(K, product), 1e-3);  // the map does act
}
