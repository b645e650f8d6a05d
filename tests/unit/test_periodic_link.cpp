// PeriodicLink (docs/model.md §2): the image moves by (7), T = [I₁₂ | T_E] (9)–(10),
// K̂ = Tᵀ K T (11); a macroscopic displacement gradient with the skew part taken
// by the rotations strains every link affinely.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "analysis/elastic_constants.hpp"
#include "elements/periodic_link.hpp"

namespace linkfem {
namespace {

using Vec18 = Eigen::Matrix<double, 18, 1>;
using Mat18 = Eigen::Matrix<double, 18, 18>;

const Mat3 kD = Vec3(1.3, 0.35, 0.35).asDiagonal();
const Vec3 kCell(7.0, 8.5, 9.25);

/// The image's displacement written from (7) term by term (E = Ex Ey Ez Eyz Ezx Exy).
Vec3 image_displacement_7(const Vec3& uK, const Eigen::Vector3i& k, const Vec18& d) {
  const double Ex = d[12], Ey = d[13], Ez = d[14], Eyz = d[15], Ezx = d[16], Exy = d[17];
  const double C1 = kCell.x(), C2 = kCell.y(), C3 = kCell.z();
  return {uK.x() + Ex * k.x() * C1 + Exy * k.y() * C2,  //
          uK.y() + Ey * k.y() * C2 + Eyz * k.z() * C3,  //
          uK.z() + Ez * k.z() * C3 + Ezx * k.x() * C1};
}

/// {d_J, d_K'} from {d_J, d_K, E} by (7): rotations of the image are those of K.
Vec12 explicit_pair(const Eigen::Vector3i& k, const Vec18& d) {
  Vec12 p = d.head<12>();
  p.segment<3>(6) = image_displacement_7(d.segment<3>(6), k, d);
  return p;
}

Vec18 random_dofs(std::mt19937& g) {
  std::uniform_real_distribution<double> u(-1, 1);
  Vec18 d;
  for (int a = 0; a < 18; ++a) d[a] = u(g);
  return d;
}

const std::vector<Eigen::Vector3i> kShifts = {{1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {1, -1, 0}, {-1, 1, 1}, {2, 0, -1}};

TEST(PeriodicLink, TransformationMatchesEquationSeven) {
  std::mt19937 g(5);
  for (const auto& k : kShifts) {
    const Vec3 xJ(6.5, 0.3, 4.0), xK(0.4, 8.1, 8.9);
    const Vec3 branch = xK + k.cast<double>().cwiseProduct(kCell) - xJ;
    const PeriodicLink pl(ParticleLink(0, 1, branch, 1.1), k, kCell, 2);
    for (int trial = 0; trial < 5; ++trial) {
      const Vec18 d = random_dofs(g);
      EXPECT_NEAR((pl.T() * d - explicit_pair(k, d)).norm(), 0, 1e-13) << k.transpose();
    }
    // T has the block form [I₁₂ | T_E] with T_E nonzero only in rows 7–9 (10).
    const Mat12x18 T = pl.T();
    EXPECT_TRUE(T.leftCols(12).isIdentity(0));
    EXPECT_TRUE(T.block(0, 12, 6, 6).isZero(0));
    EXPECT_TRUE(T.block(9, 12, 3, 6).isZero(0));
  }
}

TEST(PeriodicLink, StiffnessIsTheLinkStiffnessOfTheExplicitImage) {
  std::mt19937 g(11);
  for (const auto& k : kShifts) {
    const Vec3 branch = Vec3(0.2, -0.4, 0.1) + 0.1 * k.cast<double>();
    const ParticleLink link(4, 9, branch, 0.8);
    const PeriodicLink pl(link, k, kCell, 20);
    const ElemMat Kh = pl.stiffness(kD);
    ASSERT_EQ(Kh.rows(), 18);
    EXPECT_NEAR((Kh - Kh.transpose()).norm(), 0, 1e-13 * Kh.norm());
    const Mat12 K = link.stiffness12(kD);
    // Energy and its gradient: ½ dᵀ K̂ d = ½ pᵀ K p and K̂ d = Tᵀ K p with p from (7).
    for (int trial = 0; trial < 5; ++trial) {
      const Vec18 d = random_dofs(g), e = random_dofs(g);
      const Vec12 p = explicit_pair(k, d), q = explicit_pair(k, e);
      EXPECT_NEAR(e.dot(Kh * d), q.dot(K * p), 1e-12 * K.norm() * 100);
      // strain and force of the wrapped element
      EXPECT_NEAR((pl.strain(d) - link.strain12(p)).norm(), 0, 1e-13);
      const Vec3 sigma = kD * pl.strain(d);
      const Vec12 f = link.force12(sigma);
      const ElemVec fh = pl.force(sigma);
      EXPECT_NEAR((fh.head<12>() - f).norm(), 0, 1e-13);
      // The E entries are the work conjugates of E: ∂(f·p)/∂E_m = f_K' · ∂u_K'/∂E_m.
      for (int m = 0; m < 6; ++m) {
        Vec18 dm = Vec18::Zero();
        dm[12 + m] = 1;
        const Vec3 du = image_displacement_7(Vec3::Zero(), k, dm);
        EXPECT_NEAR(fh[12 + m], f.segment<3>(6).dot(du), 1e-13) << m;
      }
      // K̂ d equals the internal force for the stress of d.
      EXPECT_NEAR((Kh * d - fh).norm(), 0, 1e-12 * Kh.norm());
    }
  }
}

TEST(PeriodicLink, NodesIncludeTheControlNode) {
  const PeriodicLink pl(ParticleLink(3, 5, Vec3(1, 0, 0), 1.0), {1, 0, 0}, kCell, 42);
  EXPECT_EQ(pl.num_nodes(), 3);
  EXPECT_EQ(pl.nodes()[0], 3);
  EXPECT_EQ(pl.nodes()[1], 5);
  EXPECT_EQ(pl.nodes()[2], 42);
}

TEST(PeriodicLink, AffineFieldGivesEveryLinkTheAffineStrain) {
  // u = H x on the particles, φ = the axial vector of skew(H), E read from H
  // (docs/model.md §2: H = [[Ex, Exy, 0], [0, Ey, Eyz], [Ezx, 0, Ez]]). Every link,
  // interior or crossing, then has ε = e_kᵀ sym(H) e_N: the affine strain.
  std::mt19937 g(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 4; ++trial) {
    Vec6 E;
    for (int m = 0; m < 6; ++m) E[m] = u(g);
    Mat3 H;
    H << E[0], E[5], 0, 0, E[1], E[3], E[4], 0, E[2];
    const Mat3 S = 0.5 * (H + H.transpose()), W = 0.5 * (H - H.transpose());
    const Vec3 phi(W(2, 1), W(0, 2), W(1, 0));  // W v = φ × v
    for (const Eigen::Vector3i& k : {Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(1, 0, 0), Eigen::Vector3i(0, 1, -1),
                                     Eigen::Vector3i(-1, 1, 1), Eigen::Vector3i(1, 1, 1)}) {
      const Vec3 xJ(6.1, 0.7, 0.2), xK(0.9, 8.0, 8.8);
      const Vec3 xKi = xK + k.cast<double>().cwiseProduct(kCell);
      const ParticleLink link(0, 1, xKi - xJ, 1.0);
      const PeriodicLink pl(link, k, kCell, 2);
      Vec18 d;
      d << H * xJ, phi, H * xK, phi, E;
      const Vec3 eps = pl.strain(d);
      const Vec3 n = link.frame().row(0).transpose();
      for (int r = 0; r < 3; ++r) {
        const Vec3 e = link.frame().row(r).transpose();
        EXPECT_NEAR(eps[r], e.dot(S * n), 1e-13) << "trial " << trial << " shift " << k.transpose() << " row " << r;
      }
      // and the same through the library's affine map (21).
      EXPECT_NEAR((eps - affine_strain_map(link.frame()) * E).norm(), 0, 1e-13);
    }
  }
}

}  // namespace
}  // namespace linkfem
