// CG + GAMG at soft shear (k_S/k_N = 10⁻³, I_R = 1.05): with PETSc's default of
// 10 iterations for GAMG's λ_max estimate the Chebyshev smoothers were unstable
// and CG stopped with DIVERGED_INDEFINITE_PC (N = 3200 and 10⁴, fresh set-up too).
// make_linear_solver now asks for 50 iterations unless the user set a value
// (src/fem/linear_solver.cpp). Checked: the solve converges with GAMG, and its
// D_e equals that of a second GAMG set-up (PETSc's 10-iteration estimate with a
// larger Chebyshev safety factor: another preconditioner, the same operator)
// within the solver tolerance; symmetric; below the affine bound (21); the user's value is kept.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <string>

#include "analysis/homogenization.hpp"
#include "analysis/homogenization_operators.hpp"
#include "analysis/sweep_model.hpp"
#include "model/build_model.hpp"
#include "packing/generator.hpp"
#include "petsc_test_main.hpp"

using namespace linkfem;

namespace {

const char* kOption = "-pc_gamg_esteig_ksp_max_it";
const char* kSafety = "-mg_levels_ksp_chebyshev_esteig";

std::string option_value() {
  char buf[64] = "";
  PetscBool set = PETSC_FALSE;
  PetscOptionsGetString(nullptr, nullptr, kOption, buf, sizeof buf, &set);
  return set ? buf : "";
}

const Packing& packing_n3200() {
  static const Packing p = [] {
    GeneratorOptions g;
    g.n = 3200;  // the smallest of the failing sizes found (N = 1000 converged)
    g.seed = 1;
    return generate_packing(g);
  }();
  return p;
}

}  // namespace

TEST(GamgSoftShear, ConvergesAndMatchesAnotherPreconditioner) {
  PetscOptionsClearValue(nullptr, kOption);
  const Packing& p = packing_n3200();
  const double kn = 1.0, ks = 1e-3;
  const Model m = build_model(elastic_model_input(p, 1.05, kn, ks, "generated"), PETSC_COMM_WORLD);
  HomogenizationResult a;
  ASSERT_NO_THROW(a = homogenize(m));
  EXPECT_NE(a.solver.find("gamg"), std::string::npos) << a.solver;
  EXPECT_EQ(option_value(), "50");

  // Second preconditioner: PETSc's 10-iteration estimate with a safety factor of 1.5
  // instead of 1.1 on λ_max (the other cure of the same fault).
  PetscOptionsSetValue(nullptr, kOption, "10");
  PetscOptionsSetValue(nullptr, kSafety, "0,0.1,0,1.5");
  HomogenizationResult b;
  ASSERT_NO_THROW(b = homogenize(m));
  PetscOptionsClearValue(nullptr, kOption);
  PetscOptionsClearValue(nullptr, kSafety);

  const double scale = b.D.cwiseAbs().maxCoeff();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      // CG stops at a relative residual of 1e-12; a soft cell amplifies it by its condition.
      EXPECT_NEAR(a.D(i, j), b.D(i, j), 1e-7 * scale) << "D" << i + 1 << j + 1;
      EXPECT_NEAR(a.D(i, j), a.D(j, i), 1e-7 * scale) << "symmetry D" << i + 1 << j + 1;
    }
  // The periodic solution relaxes the affine field: stiffness below the bound (21).
  for (int i = 0; i < 6; ++i) EXPECT_LT(a.D(i, i), a.D_affine(i, i)) << "D" << i + 1 << i + 1;
  EXPECT_GT(a.constants.E_avg, 0.0);
  EXPECT_GT(a.constants.nu_avg, 0.0);
  EXPECT_LT(a.constants.nu_avg, 0.5);
}

TEST(GamgSoftShear, UserValueIsKept) {
  const Packing& p = packing_n3200();
  const Model m = build_model(elastic_model_input(p, 1.05, 1.0, 0.25, "generated"), PETSC_COMM_WORLD);
  PetscOptionsSetValue(nullptr, kOption, "12");
  HomogenizationOperators ops(m, false);
  ops.assemble_stiffness();
  ops.set_up_solver(nullptr);
  EXPECT_EQ(option_value(), "12");
  PetscOptionsClearValue(nullptr, kOption);
}
