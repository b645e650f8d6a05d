// The homogenization's one-matrix operators (src/analysis/homogenization_operators.hpp),
// checked against the four matrices they replace, built here the direct way
// with the functions of src/fem/linear_solver.hpp: the matrix-free operator
// equals the constrained particle block K_c, P equals the stabilised copy of
// K_c, and the stored strain columns equal the full K applied to unit strains.
#include <gtest/gtest.h>
#include <petscksp.h>

#include <cmath>
#include <string>

#include "analysis/homogenization_operators.hpp"
#include "analysis/sweep_model.hpp"
#include "fem/assembler.hpp"
#include "fem/history.hpp"
#include "fem/linear_solver.hpp"
#include "model/build_model.hpp"
#include "packing/packing_io.hpp"
#include "petsc_test_main.hpp"

using namespace linkfem;

namespace {

const std::string kPacking = std::string(LINKFEM_TEST_DATA) + "/yade_N100_s1.txt";

/// max |a − b| / max |b| over the entries of two vectors.
double relative_difference(Vec a, Vec b) {
  PetscVec d;
  LF_PETSC(VecDuplicate(a, d.out()));
  LF_PETSC(VecWAXPY(d, -1.0, b, a));
  PetscReal nd = 0, nb = 0;
  LF_PETSC(VecNorm(d, NORM_INFINITY, &nd));
  LF_PETSC(VecNorm(b, NORM_INFINITY, &nb));
  return nd / nb;
}

struct Direct {
  PetscMat K, Kc, P;
  Constraints cons;
};

/// K (all couplings), K_c (particle block, constrained) and P (stabilised) as
/// separate matrices, each assembled on its own.
Direct direct_matrices(const Model& m) {
  HistoryStore history(m);
  Assembler a(m, history);
  PetscVec u = a.create_vector();
  LF_PETSC(VecZeroEntries(u));
  Direct d;
  d.K = a.create_matrix();
  a.assemble(u, nullptr, d.K, TangentKind::Elastic);
  PetscMat Kp = a.create_matrix(Coupling::ParticlesOnly);
  a.assemble(u, nullptr, Kp, TangentKind::Elastic, Coupling::ParticlesOnly);
  // In the stiffness unit, as the operators keep them (an exact power of two).
  const double unit = stiffness_unit(m, d.K);
  LF_PETSC(MatScale(d.K, 1.0 / unit));
  LF_PETSC(MatScale(Kp, 1.0 / unit));
  d.cons = make_constraints(m, {0, 1, 2, 3, 4, 5}, d.K);
  d.Kc = constrained_copy(Kp, d.cons);
  d.P = stabilised_copy(m, d.K, d.Kc, d.cons, stabilization_from_options());
  return d;
}

}  // namespace

TEST(HomogenizationOperators, EqualTheMatricesTheyReplace) {
  const Model m = build_model(elastic_model_input(read_packing(kPacking), 1.05, 1.0, 0.25, kPacking),
                              PETSC_COMM_WORLD);
  const Direct d = direct_matrices(m);
  HomogenizationOperators ops(m, false);
  ops.assemble_stiffness();
  ops.set_up_solver(nullptr);

  Mat A, P;
  LF_PETSC(KSPGetOperators(ops.solver(), &A, &P));
  PetscVec x, y_ops, y_direct;
  LF_PETSC(MatCreateVecs(d.Kc, x.out(), y_ops.out()));
  LF_PETSC(VecDuplicate(y_ops, y_direct.out()));
  PetscRandom rnd;
  LF_PETSC(PetscRandomCreate(PETSC_COMM_WORLD, &rnd));
  LF_PETSC(PetscRandomSetSeed(rnd, 7));
  LF_PETSC(PetscRandomSeed(rnd));
  LF_PETSC(VecSetRandom(x, rnd));
  LF_PETSC(PetscRandomDestroy(&rnd));

  // The Krylov operator is K_c (rounding of the shift added and taken off).
  LF_PETSC(MatMult(A, x, y_ops));
  LF_PETSC(MatMult(d.Kc, x, y_direct));
  EXPECT_LT(relative_difference(y_ops, y_direct), 1e-13);
  // The preconditioning matrix is the stabilised K_c.
  LF_PETSC(MatMult(P, x, y_ops));
  LF_PETSC(MatMult(d.P, x, y_direct));
  EXPECT_LT(relative_difference(y_ops, y_direct), 1e-14);
  // The strain columns are K e_k, the dense couplings of the full K.
  const PetscInt e0 = PetscInt(kDofsPerNode * m.control_node);
  for (int k = 0; k < 6; ++k) {
    PetscVec e;
    LF_PETSC(VecDuplicate(x, e.out()));
    set_unit_vector(e, e0 + k);
    LF_PETSC(MatMult(d.K, e, y_direct));
    EXPECT_EQ(relative_difference(ops.strain_coupling(k), y_direct), 0.0) << "column " << k;
  }
  // The assembled K_c for the mode count equals the direct one.
  PetscMat kc = ops.constrained_copy();
  LF_PETSC(MatMult(kc, x, y_ops));
  LF_PETSC(MatMult(d.Kc, x, y_direct));
  EXPECT_LT(relative_difference(y_ops, y_direct), 1e-13);
}
