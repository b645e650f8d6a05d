// elastic_constants (docs/model.md §3): orthotropic reading (28) of D_e, isotropy
// measures (29)–(32), analytic estimate (26)–(27), affine contribution (21).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "analysis/elastic_constants.hpp"

namespace linkfem {
namespace {

Mat6 isotropic(double E, double nu) {
  const double lam = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  Mat6 D = Mat6::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) D(i, j) = lam;
    D(i, i) = lam + 2 * mu;
    D(3 + i, 3 + i) = mu;
  }
  return D;
}

TEST(ElasticConstants, IsotropicGivesBackEnuGAndNoAnisotropy) {
  for (double nu : {0.2, -0.3, 0.343}) {
    const double E = 3.7;
    const ElasticConstants ec = elastic_constants(isotropic(E, nu));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(ec.E[i], E, 1e-12 * E);
      EXPECT_NEAR(ec.G[i], E / (2 * (1 + nu)), 1e-12 * E);
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(ec.nu(i, j), i == j ? 0.0 : nu, 1e-12);
    }
    EXPECT_NEAR(ec.E_avg, E, 1e-12 * E);
    EXPECT_NEAR(ec.nu_avg, nu, 1e-12);
    EXPECT_NEAR(ec.G_t, E / (2 * (1 + nu)), 1e-12 * E);
    EXPECT_NEAR(ec.anisotropy.dE, 0, 1e-12);
    EXPECT_NEAR(ec.anisotropy.dnu, 0, 1e-10);
    EXPECT_NEAR(ec.anisotropy.dG, 0, 1e-12);
    EXPECT_EQ(ec.anisotropy.delta, 0);
    EXPECT_NEAR((ec.C * ec.D - Mat6::Identity()).norm(), 0, 1e-12);
  }
}

TEST(ElasticConstants, OrthotropicFollowsConvention28) {
  // Compliance built by hand: C[i][j] = −ν_ji / E_j (28), symmetric because
  // ν_ij / E_i = ν_ji / E_j. Pick E and ν_21, ν_31, ν_32 (1-based), the rest follows.
  const Vec3 E(10, 20, 30), G(4, 5, 6);
  Mat3 nu = Mat3::Zero();  // 0-based: nu(i, j) = ν_(i+1)(j+1)
  nu(1, 0) = 0.1;
  nu(2, 0) = 0.15;
  nu(2, 1) = 0.25;
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) nu(i, j) = nu(j, i) * E[i] / E[j];
  Mat6 C = Mat6::Zero();
  for (int i = 0; i < 3; ++i) {
    C(i, i) = 1 / E[i];
    C(3 + i, 3 + i) = 1 / G[i];
    for (int j = 0; j < 3; ++j)
      if (i != j) C(i, j) = -nu(j, i) / E[j];
  }
  ASSERT_NEAR((C - C.transpose()).norm(), 0, 1e-15);
  const ElasticConstants ec = elastic_constants(C.inverse());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(ec.E[i], E[i], 1e-11);
    EXPECT_NEAR(ec.G[i], G[i], 1e-11);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(ec.nu(i, j), nu(i, j), 1e-12) << i << j;
  }
  // ν_12 = ν_21 E1/E2 = 0.05: the lateral contraction along 2 under stress along 1.
  EXPECT_NEAR(ec.nu(0, 1), 0.05, 1e-12);
  // (29)–(31) by hand.
  const double Eavg = 20, nuavg = nu.sum() / 6, Gt = Eavg / (2 * (1 + nuavg));
  double dnu = 0, dG = 0;
  for (int i = 0; i < 3; ++i) {
    dG = std::max(dG, std::abs(G[i] - Gt) / Gt);
    for (int j = 0; j < 3; ++j)
      if (i != j) dnu = std::max(dnu, std::abs(nu(i, j) - nuavg) / nuavg);
  }
  EXPECT_NEAR(ec.E_avg, Eavg, 1e-11);
  EXPECT_NEAR(ec.nu_avg, nuavg, 1e-12);
  EXPECT_NEAR(ec.anisotropy.dE, 0.5, 1e-12);
  EXPECT_NEAR(ec.anisotropy.dnu, dnu, 1e-11);
  EXPECT_NEAR(ec.anisotropy.dG, dG, 1e-11);
  EXPECT_NEAR(ec.anisotropy.delta, 0, 1e-12);
}

TEST(ElasticConstants, DeltaIsTheLargestCouplingEntry) {
  // (32): entries of D that vanish for an isotropic material: the normal–shear
  // blocks and the off-diagonal shear entries. The normal–normal ones do not count.
  Mat6 D = isotropic(2.0, 0.25);
  D(0, 4) = D(4, 0) = 0.03;
  D(3, 5) = D(5, 3) = -0.05;
  D(1, 2) = D(2, 1) = D(1, 2) + 0.2;
  const ElasticConstants ec = elastic_constants(D);
  EXPECT_NEAR(ec.anisotropy.delta, 0.05 / ec.E_avg, 1e-14);
}

TEST(ElasticConstants, AnalyticEstimate26And27) {
  // k_S = 0: ν = 1/4, E = k_N s (2)/(4)/3 = k_N s / 6 with s = Σ A L / V.
  auto a = analytic_estimate(2.0, 0.0, 3.0);
  EXPECT_NEAR(a.nu, 0.25, 1e-15);
  EXPECT_NEAR(a.E, 2.0 * 3.0 / 6.0, 1e-15);
  // k_S = k_N: ν = 0, E = k_N s · 5/5 / 3.
  a = analytic_estimate(1.5, 1.5, 0.9);
  EXPECT_NEAR(a.nu, 0, 1e-15);
  EXPECT_NEAR(a.E, 1.5 * 0.9 / 3.0, 1e-15);
  // k_S/k_N → ∞: ν → −1.
  EXPECT_NEAR(analytic_estimate(1.0, 1e9, 1.0).nu, -1.0, 1e-8);
}

TEST(ElasticConstants, AffineContributionOfAnAxialLink) {
  // Link along x (frame x, y, z), A = 2, L = 3, D = diag(k_N, k_S, k_S):
  // ε_N = Ex, ε_S1 = Exy/2, ε_S2 = Ezx/2 → A L (k_N at xx, k_S/4 at zx and xy).
  const Mat3 D = Vec3(5.0, 1.2, 1.2).asDiagonal();
  const Mat6 c = affine_contribution(Mat3::Identity(), 2.0, 3.0, D);
  Mat6 expect = Mat6::Zero();
  expect(0, 0) = 6 * 5.0;
  expect(4, 4) = expect(5, 5) = 6 * 1.2 / 4;
  EXPECT_NEAR((c - expect).norm(), 0, 1e-14);
}

TEST(ElasticConstants, VoigtOrder) {
  Mat3 s;
  s << 1, 6, 5, 6, 2, 4, 5, 4, 3;
  Vec6 v;
  v << 1, 2, 3, 4, 5, 6;
  EXPECT_EQ(voigt(s), v);
}

}  // namespace
}  // namespace linkfem
