// ParticleLink (docs/model.md §1): B of (5)–(6) in the rigid-motion-consistent form,
// K = (A/L) Bᵀ D B (14), its 9 zero-energy modes, i↔j symmetry, independence of e_S1.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cmath>

#include "elements/particle_link.hpp"

namespace linkfem {
namespace {

using Mat = Eigen::MatrixXd;

const Mat3 kD = Vec3(1.7, 0.4, 0.4).asDiagonal();  // k_N, k_S, k_S (12)–(13)
const Vec3 kBranch(0.9, -1.3, 0.6);                 // oblique, L ≈ 1.69
const double kArea = 2.3;

/// The facet jump of docs/model.md §1 written out independently: the facet point
/// x_i + Δ moves with i as u_i + φ_i × Δ and with j as u_j − φ_j × Δ.
Vec3 hand_jump(const Vec3& branch, const Vec12& d) {
  const Vec3 h = 0.5 * branch;
  const Vec3 with_i = d.segment<3>(0) + d.segment<3>(3).cross(h);
  const Vec3 with_j = d.segment<3>(6) - d.segment<3>(9).cross(h);
  return with_j - with_i;
}

/// Rigid motion of the pair (centre i at the origin): translation t, rotation ω.
Vec12 rigid(const Vec3& branch, const Vec3& t, const Vec3& w) {
  Vec12 d;
  d << t, w, t + w.cross(branch), w;
  return d;
}

TEST(ParticleLink, FrameIsOrthonormalRightHandedAlongBranch) {
  const ParticleLink l(0, 1, kBranch, kArea);
  const Mat3 e = l.frame();
  EXPECT_NEAR((e * e.transpose() - Mat3::Identity()).norm(), 0, 1e-14);
  EXPECT_NEAR(e.determinant(), 1.0, 1e-14);
  EXPECT_NEAR((e.row(0).transpose() - kBranch.normalized()).norm(), 0, 1e-14);
  EXPECT_NEAR(l.length(), std::sqrt(0.81 + 1.69 + 0.36), 1e-14);
  EXPECT_NEAR((l.half_branch() - 0.5 * kBranch).norm(), 0, 1e-15);
}

TEST(ParticleLink, BAgainstHandMatrixForAnAxialLink) {
  // Branch 2·e_x: Δ = (1, 0, 0); e_N = x, the frame's e_S1 is y here, e_S2 = z.
  // B_l row 1: [-1 0 0 0 -Δz Δy 1 0 0 0 -Δz Δy] = [-1 0 0 0 0 0 1 0 0 0 0 0]
  // row 2: [0 -1 0 Δz 0 -Δx 0 1 0 Δz 0 -Δx], row 3: [0 0 -1 -Δy Δx 0 0 0 1 -Δy Δx 0].
  const ParticleLink l(0, 1, Vec3(2, 0, 0), kArea);
  ASSERT_NEAR((l.frame() - Mat3::Identity()).norm(), 0, 1e-15) << "frame assumption of this hand test";
  Mat3x12 expect;
  expect << -1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0,  //
      0, -1, 0, 0, 0, -1, 0, 1, 0, 0, 0, -1,      //
      0, 0, -1, 0, 1, 0, 0, 0, 1, 0, 1, 0;
  EXPECT_EQ(l.B(), expect);
  // K = (A/L) Bᵀ D B with L = 2: the normal entry K(u_i, u_i) = A k_N / L,
  // the shear entry K(v_i, v_i) = A k_S / L, K(φz_i, φz_j) = A k_S / L · Δx².
  const Mat12 K = l.stiffness12(kD);
  EXPECT_NEAR(K(0, 0), kArea * 1.7 / 2, 1e-14);
  EXPECT_NEAR(K(0, 6), -kArea * 1.7 / 2, 1e-14);
  EXPECT_NEAR(K(1, 1), kArea * 0.4 / 2, 1e-14);
  EXPECT_NEAR(K(5, 11), kArea * 0.4 / 2, 1e-14);
  EXPECT_NEAR(K(1, 5), kArea * 0.4 / 2, 1e-14);  // v_i pushes φz_i: B(1,1) B(1,5) = (-1)(-1)
  EXPECT_NEAR(K(3, 3), 0, 1e-14);                  // twist about the axis: no spring
}

TEST(ParticleLink, BAgainstHandJumpForAnObliqueLink) {
  const ParticleLink l(0, 1, kBranch, kArea);
  const Mat3x12 B = l.B();
  for (int c = 0; c < 12; ++c) {
    const Vec12 d = Vec12::Unit(c);
    EXPECT_NEAR((B.col(c) - l.frame() * hand_jump(kBranch, d)).norm(), 0, 1e-14) << "column " << c;
  }
  const Vec12 d = Vec12::LinSpaced(-0.7, 1.1);
  EXPECT_NEAR((l.strain12(d) - l.frame() * hand_jump(kBranch, d) / l.length()).norm(), 0, 1e-14);
}

TEST(ParticleLink, StiffnessIsSymmetricPsdRankThree) {
  const ParticleLink l(3, 7, kBranch, kArea);
  const Mat12 K = l.stiffness12(kD);
  EXPECT_NEAR((K - K.transpose()).norm(), 0, 1e-14 * K.norm());
  const Mat Kd = K;
  Eigen::SelfAdjointEigenSolver<Mat> es(Kd);
  const auto ev = es.eigenvalues();  // ascending
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(ev[k], 0, 1e-13 * ev[11]) << k;
  for (int k = 9; k < 12; ++k) EXPECT_GT(ev[k], 1e-3 * ev[11]) << k;
  // K = (A/L) Bᵀ D B and the internal force f = A Bᵀ σ(ε) agree (14).
  const Vec12 d = Vec12::LinSpaced(0.3, -0.8);
  EXPECT_NEAR((K * d - l.force12(kD * l.strain12(d))).norm(), 0, 1e-13 * K.norm());
}

TEST(ParticleLink, NineZeroEnergyModesAreRigidMotionsAndCounterRotations) {
  const ParticleLink l(0, 1, kBranch, kArea);
  const Mat12 K = l.stiffness12(kD);
  Mat modes(12, 9);
  for (int k = 0; k < 3; ++k) {
    modes.col(k) = rigid(kBranch, Vec3::Unit(k), Vec3::Zero());
    modes.col(3 + k) = rigid(kBranch, Vec3::Zero(), Vec3::Unit(k));
    Vec12 c = Vec12::Zero();  // φ_i = −φ_j
    c.segment<3>(3) = Vec3::Unit(k);
    c.segment<3>(9) = -Vec3::Unit(k);
    modes.col(6 + k) = c;
  }
  EXPECT_EQ(Eigen::ColPivHouseholderQR<Mat>(modes).rank(), 9);
  for (int k = 0; k < 9; ++k) {
    EXPECT_NEAR((K * modes.col(k)).norm(), 0, 1e-14 * K.norm()) << "mode " << k;
    EXPECT_NEAR(l.strain12(modes.col(k)).norm(), 0, 1e-15) << "mode " << k;
  }
}

TEST(ParticleLink, RigidRotationGivesZeroStrain) {
  const ParticleLink l(0, 1, kBranch, kArea);
  const Vec3 w(0.3, -0.2, 0.7), t(1.0, 2.0, -0.5);
  EXPECT_NEAR(l.strain12(rigid(kBranch, t, w)).norm(), 0, 1e-15);
  // The form printed in the study (φ_i columns of the opposite sign) would
  // strain the link: the jump would be −2 φ_i × Δ ≠ 0 for this motion.
  EXPECT_GT((2 * w.cross(0.5 * kBranch)).norm(), 0.1);
}

TEST(ParticleLink, SwappingEndsLeavesStiffnessUnchanged) {
  const ParticleLink a(0, 1, kBranch, kArea), b(1, 0, -kBranch, kArea);
  const Mat12 Ka = a.stiffness12(kD), Kb = b.stiffness12(kD);
  // b's DOF order is (j, i): permute its blocks back to (i, j).
  Eigen::PermutationMatrix<12> P;
  for (int k = 0; k < 6; ++k) {
    P.indices()[k] = 6 + k;
    P.indices()[6 + k] = k;
  }
  const Mat12 Kb_ij = P.transpose() * Kb * P;
  EXPECT_NEAR((Ka - Kb_ij).norm(), 0, 1e-14 * Ka.norm());
  // The strain is the same too (e_N flips with the jump; shear axes flip with e_N).
  const Vec12 d = Vec12::LinSpaced(-1, 1);
  const Vec12 d_ji = P * d;
  EXPECT_NEAR(std::abs(a.strain12(d)[0] - b.strain12(d_ji)[0]), 0, 1e-14);
  EXPECT_NEAR(std::abs(a.strain12(d).tail<2>().norm() - b.strain12(d_ji).tail<2>().norm()), 0, 1e-14);
}

TEST(ParticleLink, IndependentOfTheChoiceOfShearAxis) {
  const ParticleLink l(0, 1, kBranch, kArea);
  const Mat12 K = l.stiffness12(kD);
  // (a) The same link with e_S1 turned by θ about e_N: K from (14) with B' = e' B_l.
  const Mat3x12 Bl = l.frame().transpose() * l.B();
  for (double theta : {0.3, 1.1, 2.9}) {
    const Mat3 turn = Eigen::AngleAxisd(theta, l.frame().row(0).transpose()).toRotationMatrix();
    Mat3 e2 = l.frame() * turn.transpose();  // rows turned by θ about e_N
    EXPECT_NEAR((e2.row(0) - l.frame().row(0)).norm(), 0, 1e-14);
    const Mat3x12 B2 = e2 * Bl;
    const Mat12 K2 = (l.area() / l.length()) * B2.transpose() * kD * B2;
    EXPECT_NEAR((K2 - K).norm(), 0, 1e-13 * K.norm()) << theta;
  }
  // (b) Through the class: a rotated link picks its own e_S1 (not the rotated
  // one); K must still be the rotated K: K(Q b) = Q̂ K(b) Q̂ᵀ, Q̂ = diag(Q, Q, Q, Q).
  for (const Vec3& axis : {Vec3(1, 2, 3), Vec3(-1, 0.2, 0.1), Vec3(0, 0, 1)}) {
    const Mat3 Q = Eigen::AngleAxisd(0.83, axis.normalized()).toRotationMatrix();
    const ParticleLink r(0, 1, Q * kBranch, kArea);
    ASSERT_GT((r.frame().row(1).transpose() - Q * l.frame().row(1).transpose()).norm(), 1e-3)
        << "the rotated link should have chosen a different e_S1";
    Mat12 Qh = Mat12::Zero();
    for (int k = 0; k < 4; ++k) Qh.block<3, 3>(3 * k, 3 * k) = Q;
    EXPECT_NEAR((r.stiffness12(kD) - Qh * K * Qh.transpose()).norm(), 0, 1e-13 * K.norm());
  }
}

TEST(ParticleLink, FacetForceIsEqualAndOppositeAndMatchesForceVector) {
  const ParticleLink l(0, 1, kBranch, kArea);
  const Vec3 sigma(0.5, -0.2, 0.9);
  const Vec12 f = l.force12(sigma);
  EXPECT_NEAR((f.segment<3>(6) - l.facet_force(sigma)).norm(), 0, 1e-14);
  EXPECT_NEAR((f.segment<3>(0) + l.facet_force(sigma)).norm(), 0, 1e-14);
  // Each particle's moment is Δ × F about its own centre (facet at the midpoint).
  const Vec3 F = l.facet_force(sigma), h = l.half_branch();
  EXPECT_NEAR((f.segment<3>(3) - h.cross(-F)).norm(), 0, 1e-14);
  EXPECT_NEAR((f.segment<3>(9) - (-h).cross(F)).norm(), 0, 1e-14);
}

TEST(ParticleLink, ZeroLengthIsRejected) {
  EXPECT_THROW(ParticleLink(0, 1, Vec3::Zero(), 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace linkfem
