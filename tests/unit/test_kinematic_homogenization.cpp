// Kinematic (affine boundary layer) homogenization against independent values:
// - simple cubic cells: the affine field is exact, so D = the closed form of
//   docs/derivations.md whatever the boundary conditions; the cut specimen
//   (no links through the faces) loses exactly the fraction 1/n of the links
//   of each direction, so D_open = (n−1)/n × the closed form;
// - the 400-sphere packing made by an external DEM program: periodic ≤
//   kinematic ≤ affine bound (21) in the energy sense (eigenvalues of the
//   differences), boundary reactions = Love–Weber average of the cut
//   specimen, D − D_open = (21) of the crossing links, and a layer that
//   swallows the whole cell gives the affine bound itself.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>

#include "analysis/homogenization.hpp"
#include "analysis/kinematic_homogenization.hpp"
#include "materials/link_elastic.hpp"
#include "model/build_model.hpp"
#include "packing/packing_io.hpp"
#include "cell_fixtures.hpp"
#include "petsc_test_main.hpp"

namespace linkfem {
namespace {

using test::make_input;
using test::rel;
using test::simple_cubic;
using test::simple_cubic_closed_form;

/// Smallest eigenvalue of the symmetric part of A − B, relative to ‖B‖.
double min_eig_of_difference(const Mat6& A, const Mat6& B) {
  const Mat6 d = 0.5 * ((A - B) + (A - B).transpose());
  return Eigen::SelfAdjointEigenSolver<Mat6>(d).eigenvalues().minCoeff() / B.norm();
}

constexpr double kN = 2.0, kS = 0.6;  // distinct, to catch swapped factors

class KinematicSimpleCubic : public ::testing::TestWithParam<int> {};

TEST_P(KinematicSimpleCubic, BoundaryConditionsDoNotChangeTheClosedForm) {
  const int n = GetParam();
  const Model m = build_model(make_input(simple_cubic(n, 1.0), 1.001, kN, kS), PETSC_COMM_WORLD);
  const KinematicHomogenizationResult r = homogenize_kinematic(m, 2.0);
  const Mat6 D0 = simple_cubic_closed_form(kN, kS);
  EXPECT_LT(rel(r.D, D0), 1e-8) << "D =\n" << r.D << "\nclosed form =\n" << D0;
  EXPECT_LT(rel(r.D_open, D0 * (n - 1.0) / n), 1e-8) << "D_open =\n" << r.D_open;
  EXPECT_LT(rel(r.D_open_reactions, r.D_open), 1e-8);
  // Centres at 1, 3, ..., 2n − 1: those at 1 and 2n − 1 are within 2 of a face.
  EXPECT_EQ(r.n_interior, Index(n - 2) * (n - 2) * (n - 2));
  EXPECT_EQ(r.n_boundary + r.n_interior, Index(n) * n * n);
  // And the periodic conditions agree, on the same model.
  EXPECT_LT(rel(homogenize(m).D, D0), 1e-8);
}

// n = 4: the 2×2×2 interior can counter-rotate (gear-like zero-energy modes);
// n = 5: a 3×3×3 interior.
INSTANTIATE_TEST_SUITE_P(Cells, KinematicSimpleCubic, ::testing::Values(4, 5));

// D is linear in the stiffness: k_N, k_S scaled by 1e-300 scale D and D_open by
// the same factor (an unscaled solve gave NaN there).
TEST(KinematicSimpleCubic, TinyStiffnessScalesD) {
  const double s = 1e-300;
  const Model m = build_model(make_input(simple_cubic(4, 1.0), 1.001, s * kN, s * kS), PETSC_COMM_WORLD);
  const KinematicHomogenizationResult r = homogenize_kinematic(m, 2.0);
  const Mat6 D0 = simple_cubic_closed_form(kN, kS);
  EXPECT_LT(rel(Mat6(r.D / s), D0), 1e-8) << "D / 1e-300 =\n" << r.D / s;
  EXPECT_LT(rel(Mat6(r.D_open / s), D0 * 3.0 / 4.0), 1e-8);
}

TEST(KinematicSimpleCubic, ThinLayerIsRefused) {
  const Model m = build_model(make_input(simple_cubic(4, 1.0), 1.001, kN, kS), PETSC_COMM_WORLD);
  // Centres 1 from the faces, links of length 2 through them: a layer of 0.5
  // holds no particle, so the crossing links have free ends.
  EXPECT_THROW(homogenize_kinematic(m, 0.5), std::invalid_argument);
}

class KinematicRandom : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Packing p = read_packing(std::string(LINKFEM_TEST_DATA) + "/yade_N400_s1.txt");
    model_ = new Model(build_model(make_input(p, 1.05, kN, kS), PETSC_COMM_WORLD));
    per_ = new HomogenizationResult(homogenize(*model_));
    kin_ = new KinematicHomogenizationResult(homogenize_kinematic(*model_, 2.0 * 1.05));
  }
  static void TearDownTestSuite() {
    delete kin_;
    delete per_;
    delete model_;
  }
  static Model* model_;
  static HomogenizationResult* per_;
  static KinematicHomogenizationResult* kin_;
};
Model* KinematicRandom::model_ = nullptr;
HomogenizationResult* KinematicRandom::per_ = nullptr;
KinematicHomogenizationResult* KinematicRandom::kin_ = nullptr;

TEST_F(KinematicRandom, PeriodicBelowKinematicBelowAffine) {
  const Mat6& Dk = kin_->D;
  const Mat6 Dp = 0.5 * (per_->D + per_->D.transpose());
  EXPECT_LT((Dk - Dk.transpose()).norm() / Dk.norm(), 1e-8);
  EXPECT_GT(min_eig_of_difference(Dk, Dp), -1e-9) << "kinematic\n" << Dk << "\nperiodic\n" << Dp;
  EXPECT_GT(min_eig_of_difference(per_->D_affine, Dk), -1e-9);
  // Strictly: the boundary layer holds a part of the particles, the interior relaxes.
  EXPECT_GT(kin_->constants.E_avg, per_->constants.E_avg * (1 + 1e-3));
  EXPECT_LT(kin_->constants.E_avg, elastic_constants(per_->D_affine).E_avg * (1 - 1e-3));
  EXPECT_LT(rel(kin_->D_affine, per_->D_affine), 1e-12);
  EXPECT_GT(kin_->n_interior, 0);
  EXPECT_GT(kin_->n_boundary, 0);
  std::printf("[ N400 ] E_avg periodic %.5f kinematic %.5f cut %.5f affine %.5f; nu_avg %.4f %.4f %.4f\n",
              per_->constants.E_avg, kin_->constants.E_avg, kin_->constants_open.E_avg,
              elastic_constants(per_->D_affine).E_avg, per_->constants.nu_avg, kin_->constants.nu_avg,
              kin_->constants_open.nu_avg);
}

TEST_F(KinematicRandom, BoundaryReactionsEqualLoveWeber) {
  EXPECT_LT(rel(kin_->D_open_reactions, kin_->D_open), 1e-8)
      << "reactions\n" << kin_->D_open_reactions << "\nLove-Weber\n" << kin_->D_open;
}

TEST_F(KinematicRandom, CrossingLinksAreAffine) {
  EXPECT_LT(rel(kin_->D - kin_->D_open, kin_->D_cross_affine), 1e-10);
}

TEST_F(KinematicRandom, LayerOverTheWholeCellGivesTheAffineBound) {
  const KinematicHomogenizationResult all = homogenize_kinematic(*model_, model_->cell.maxCoeff());
  EXPECT_EQ(all.n_interior, 0);
  EXPECT_LT(rel(all.D, per_->D_affine), 1e-12);
}

}  // namespace
}  // namespace linkfem
