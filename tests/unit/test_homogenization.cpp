// Elastic homogenization (docs/model.md §3) end to end, in process:
// - simple cubic cells of touching spheres against the closed form of
//   docs/derivations.md, including the even cell with its "gear" modes;
// - a random packing made by an external DEM program: D_e symmetric positive
//   definite, below the affine bound (21), reactions = Love–Weber average, the
//   rattler and zero-energy-mode counts against independent counts, and D_e
//   against a dense pseudo-inverse Schur complement;
// - invariance under translation and a 90° rotation of the packing.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>

#include "analysis/homogenization.hpp"
#include "materials/link_elastic.hpp"
#include "model/build_model.hpp"
#include "model/link_search.hpp"
#include "packing/packing_io.hpp"
#include "cell_fixtures.hpp"
#include "petsc_test_main.hpp"

namespace linkfem {
namespace {

using Mat = Eigen::MatrixXd;

using test::make_input;
using test::rel;
using test::simple_cubic;
using test::simple_cubic_closed_form;

Packing yade(int n) {
  return read_packing(std::string(LINKFEM_TEST_DATA) + "/yade_N" + std::to_string(n) + "_s1.txt");
}

HomogenizationResult run(const Packing& p, double ratio, double kn, double ks, Model* keep = nullptr) {
  const ModelInput in = make_input(p, ratio, kn, ks);
  Model m = build_model(in, PETSC_COMM_WORLD);
  HomogenizationResult r = homogenize(m);
  if (keep) *keep = std::move(m);
  return r;
}

constexpr double kN = 2.0, kS = 0.6;  // k_S/k_N = 0.3; distinct to catch swapped factors

// ---------------------------------------------------------------- simple cubic

class SimpleCubic : public ::testing::TestWithParam<int> {};

TEST_P(SimpleCubic, MatchesClosedForm) {
  const int n = GetParam();
  Model m;
  // I_R slightly above 1: touching neighbours at L = a are linked despite
  // rounding; the next ones are at √2 a.
  const HomogenizationResult r = run(simple_cubic(n, 1.0), 1.001, kN, kS, &m);
  const Mat6 D0 = simple_cubic_closed_form(kN, kS);
  EXPECT_LT(rel(r.D, D0), 1e-8) << "D_e =\n" << r.D << "\nclosed form =\n" << D0;
  EXPECT_LT(rel(r.D_love_weber, D0), 1e-8);
  // The affine field with φ = skew part is the exact solution here, so the
  // affine bound (21) is attained.
  EXPECT_LT(rel(r.D_affine, D0), 1e-12);
  EXPECT_EQ(m.stats.n_links, 3 * n * n * n);
  EXPECT_EQ(m.stats.n_rattlers, 0);
  EXPECT_EQ(m.stats.n_periodic_links, 3 * n * n);
  // ν = 0, E = D11, G = D44 (the compliance of a diagonal D).
  EXPECT_NEAR(r.constants.nu_avg, 0, 1e-8);
  EXPECT_NEAR(r.constants.E_avg, M_PI * kN / 4, 1e-8);
  // Gear modes (docs/model.md §1): φ_z = (−1)^(i+j) g(k) and the two other axes,
  // n free values each, periodic only for even n.
  EXPECT_EQ(r.zero_energy_modes, n % 2 == 0 ? 3 * n : 0);
}

INSTANTIATE_TEST_SUITE_P(Cells, SimpleCubic, ::testing::Values(4, 5));

/// The gear modes of docs/model.md §1 written out: they must be zero-energy modes of K.
TEST(SimpleCubicGears, GearVectorsHaveZeroEnergy) {
  const int n = 4;
  Model m;
  const ModelInput in = make_input(simple_cubic(n, 1.0), 1.001, kN, kS);
  m = build_model(in, PETSC_COMM_WORLD);
  const Index ndof = kDofsPerNode * m.n_nodes();
  Mat K = Mat::Zero(ndof, ndof);
  for (const auto& l : m.links) {
    const ElemMat ke = l.element->stiffness(l.material->elastic_stiffness());
    const auto nodes = l.element->nodes();
    for (int a = 0; a < l.element->num_nodes(); ++a)
      for (int b = 0; b < l.element->num_nodes(); ++b)
        K.block(6 * nodes[a], 6 * nodes[b], 6, 6) += ke.block(6 * a, 6 * b, 6, 6);
  }
  for (int axis = 0; axis < 3; ++axis)
    for (int layer = 0; layer < n; ++layer) {
      Eigen::VectorXd v = Eigen::VectorXd::Zero(ndof);
      for (Index node = 0; node < m.n_particle_nodes; ++node) {
        const Vec3 x = m.x(node);
        int idx[3];
        for (int d = 0; d < 3; ++d) idx[d] = int(std::floor(x[d] / 2.0));
        if (idx[axis] != layer) continue;
        const int s = (idx[(axis + 1) % 3] + idx[(axis + 2) % 3]) % 2 ? -1 : 1;
        v[6 * node + 3 + axis] = s;
      }
      EXPECT_NEAR(v.dot(K * v), 0, 1e-12 * K.norm()) << "axis " << axis << " layer " << layer;
    }
}

/// Without stabilisation (-linkfem_stabilization 0) the preconditioner is the
/// singular Kc itself. PETSc's own Cholesky meets the zero pivots of the gear
/// modes and fails; with the default stabilisation the same factorisation gives
/// the exact D_e. MUMPS, the default, quietly survives the singular matrix (the
/// gear components of the load are zero, so its null-pivot garbage does not
/// reach the reactions): there we assert only that it never gives a wrong D_e.
TEST(SimpleCubicGears, PlainFactorisationBreaksDownStabilisedIsExact) {
  const Packing p = simple_cubic(4, 1.0);
  const Mat6 D0 = simple_cubic_closed_form(kN, kS);
  {
    test::ScopedOption native("-pc_factor_mat_solver_type", "petsc");
    {
      test::ScopedOption plain("-linkfem_stabilization", "0");
      EXPECT_THROW(run(p, 1.001, kN, kS), std::runtime_error) << "the singular factorisation should fail";
    }
    EXPECT_LT(rel(run(p, 1.001, kN, kS).D, D0), 1e-8);
  }
  bool failed = false;
  std::string why;
  Mat6 D_plain = Mat6::Zero();
  {
    test::ScopedOption plain("-linkfem_stabilization", "0");
    try {
      D_plain = run(p, 1.001, kN, kS).D;
    } catch (const std::exception& e) {
      failed = true;
      why = e.what();
    }
  }
  std::printf("[ MUMPS, no stabilisation ] %s; rel. error %.3e\n", failed ? why.c_str() : "no error",
              failed ? -1.0 : rel(D_plain, D0));
  EXPECT_TRUE(failed || rel(D_plain, D0) < 1e-8) << "a silently wrong D_e:\n" << D_plain;
  EXPECT_LT(rel(run(p, 1.001, kN, kS).D, D0), 1e-8);
}

// ------------------------------------------------------------ random packing

/// Dense reference: K assembled from the elements, pinned translations and E
/// split off; D = (K_EE − K_Ef K_ff⁺ K_fE)/V with the pseudo-inverse, which is
/// exact when the zero-energy modes are orthogonal to the loads. Also the
/// nullity of K_ff (eigenvalues below 1e-9 of the largest).
struct DenseReference {
  Mat6 D;
  long nullity;
  double gap_low, gap_high;  ///< largest "zero" and smallest nonzero eigenvalue / max
};

DenseReference dense_reference(const Model& m) {
  const Index ndof = kDofsPerNode * m.n_nodes();
  Mat K = Mat::Zero(ndof, ndof);
  for (const auto& l : m.links) {
    const ElemMat ke = l.element->stiffness(l.material->elastic_stiffness());
    const auto nodes = l.element->nodes();
    for (int a = 0; a < l.element->num_nodes(); ++a)
      for (int b = 0; b < l.element->num_nodes(); ++b)
        K.block(6 * nodes[a], 6 * nodes[b], 6, 6) += ke.block(6 * a, 6 * b, 6, 6);
  }
  std::vector<Index> free;
  for (Index d = 0; d < kDofsPerNode * m.n_particle_nodes; ++d)
    if (!(d / kDofsPerNode == m.pinned_node && d % kDofsPerNode < 3)) free.push_back(d);
  const Index nf = Index(free.size()), e0 = kDofsPerNode * m.control_node;
  Mat Kff(nf, nf), KfE(nf, 6);
  for (Index a = 0; a < nf; ++a) {
    for (Index b = 0; b < nf; ++b) Kff(a, b) = K(free[a], free[b]);
    for (int e = 0; e < 6; ++e) KfE(a, e) = K(free[a], e0 + e);
  }
  Eigen::SelfAdjointEigenSolver<Mat> es(Kff);
  const auto& ev = es.eigenvalues();
  const double tol = 1e-9 * ev.maxCoeff();
  DenseReference ref{};
  ref.gap_low = 0;
  ref.gap_high = ev.maxCoeff();
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(nf);
  for (Index k = 0; k < nf; ++k) {
    if (ev[k] < tol) {
      ++ref.nullity;
      ref.gap_low = std::max(ref.gap_low, std::abs(ev[k]));
    } else {
      inv[k] = 1 / ev[k];
      ref.gap_high = std::min(ref.gap_high, ev[k]);
    }
  }
  ref.gap_low /= ev.maxCoeff();
  ref.gap_high /= ev.maxCoeff();
  const Mat Y = es.eigenvectors().transpose() * KfE;
  const Mat schur = K.block(e0, e0, 6, 6) - Y.transpose() * inv.asDiagonal() * Y;
  ref.D = schur / m.volume;
  return ref;
}

/// Rattlers counted independently: repeatedly drop particles with < 2 links
/// in the brute-force-checked link list, by whole sweeps.
long count_rattlers(Index n, std::vector<LinkEdge> links) {
  std::vector<bool> alive(n, true);
  bool changed = true;
  while (changed) {
    changed = false;
    std::vector<int> deg(n, 0);
    for (const auto& l : links)
      if (alive[l.i] && alive[l.j]) ++deg[l.i], ++deg[l.j];
    for (Index a = 0; a < n; ++a)
      if (alive[a] && deg[a] < 2) alive[a] = false, changed = true;
  }
  return std::count(alive.begin(), alive.end(), false);
}

class RandomPacking : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(RandomPacking, PropertiesOfDe) {
  const auto [n, ratio] = GetParam();
  const Packing p = yade(n);
  Model m;
  const HomogenizationResult r = run(p, ratio, kN, kS, &m);
  const Mat6& D = r.D;
  const double norm = D.norm();
  std::printf("[ N%d I_R %.2f ] rattlers %ld, two-link %ld, zero-energy modes %ld, links %ld, E %.4f nu %.4f\n",
              n, ratio, long(m.stats.n_rattlers), long(m.stats.n_two_link), r.zero_energy_modes,
              long(m.stats.n_links), r.constants.E_avg, r.constants.nu_avg);
  // Symmetric (the raw reactions, before elastic_constants symmetrises).
  EXPECT_LT((D - D.transpose()).norm(), 1e-9 * norm);
  // Positive definite.
  Eigen::SelfAdjointEigenSolver<Mat6> es(0.5 * (D + D.transpose()));
  EXPECT_GT(es.eigenvalues().minCoeff(), 1e-3 * es.eigenvalues().maxCoeff());
  // Below the affine bound (21) in the energy sense: D_affine − D_e ⪰ 0.
  Eigen::SelfAdjointEigenSolver<Mat6> gap(r.D_affine - 0.5 * (D + D.transpose()));
  EXPECT_GT(gap.eigenvalues().minCoeff(), -1e-10 * norm);
  // ... and strictly below for a disordered packing (non-affine relaxation).
  EXPECT_GT(gap.eigenvalues().maxCoeff(), 1e-3 * norm);
  // Reactions on the E DOFs = Love–Weber average of the link forces.
  EXPECT_LT(rel(r.D_love_weber, D), 1e-8);
  // Counts: rattlers by an independent peel of the link list, zero-energy
  // modes by the nullity of the dense constrained stiffness.
  EXPECT_EQ(m.stats.n_rattlers, count_rattlers(Index(p.size()), find_links_whole_packing(p, ratio)));
  EXPECT_EQ(m.stats.n_particles + m.stats.n_rattlers, Index(p.size()));
  if (p.size() > 100) return;  // the dense O(n³) reference only on the small packing
  const DenseReference ref = dense_reference(m);
  std::printf("[ N%d I_R %.2f ] dense nullity %ld (largest zero %.1e, smallest nonzero %.1e of max)\n", n, ratio,
              ref.nullity, ref.gap_low, ref.gap_high);
  EXPECT_EQ(r.zero_energy_modes, ref.nullity);
  // Each kept particle with exactly 2 links has its free rotation about the
  // line of its two links (docs/model.md §1): at least that many modes.
  EXPECT_GE(ref.nullity, m.stats.n_two_link);
  // D_e against the dense pseudo-inverse Schur complement.
  EXPECT_LT(rel(D, ref.D), 1e-8) << "PETSc D =\n" << D << "\ndense D =\n" << ref.D;
}

// I_R = 1.0 leaves 2 rattlers in the 100-particle packing: the peel is exercised.
INSTANTIATE_TEST_SUITE_P(Yade, RandomPacking,
                         ::testing::Values(std::make_tuple(100, 1.0), std::make_tuple(100, 1.05), std::make_tuple(400, 1.05),
                                           std::make_tuple(100, 1.3)));

// ----------------------------------------------------------------- invariance

Packing wrapped(Packing p) {
  for (auto& x : p.x)
    for (int d = 0; d < 3; ++d) {
      x[d] = std::fmod(x[d], p.cell[d]);
      if (x[d] < 0) x[d] += p.cell[d];
      if (x[d] >= p.cell[d]) x[d] -= p.cell[d];
    }
  return p;
}

TEST(Invariance, TranslationWithWrapLeavesDeUnchanged) {
  const Packing p = yade(100);
  const Mat6 D = run(p, 1.05, kN, kS).D;
  std::mt19937 g(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 2; ++trial) {
    Packing q = p;
    const Vec3 t(u(g) * p.cell.x(), u(g) * p.cell.y(), u(g) * p.cell.z());
    for (auto& x : q.x) x += t;
    q = wrapped(q);
    EXPECT_LT(rel(run(q, 1.05, kN, kS).D, D), 1e-9) << "translation " << t.transpose();
  }
}

/// The 6×6 Voigt map of a rotation R for stresses: σ' = R σ Rᵀ ⇔ σ'_v = Q σ_v.
/// With engineering shear strains ε'_v = Q⁻ᵀ ε_v, so D' = Q D Qᵀ.
Mat6 voigt_rotation(const Mat3& R) {
  Mat6 Q;
  const int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {2, 0}, {0, 1}};
  for (int m = 0; m < 6; ++m) {
    Mat3 S = Mat3::Zero();
    S(pairs[m][0], pairs[m][1]) = S(pairs[m][1], pairs[m][0]) = 1;
    Q.col(m) = voigt(R * S * R.transpose());
  }
  return Q;
}

TEST(Invariance, RotationBy90DegreesPermutesDe) {
  const Packing p = yade(100);
  const double C = p.cell.x();
  ASSERT_EQ(p.cell, Vec3::Constant(C)) << "a 90° rotation needs a cubic cell";
  Mat3 R;  // about z: e_x → e_y, e_y → −e_x
  R << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  Packing q = p;
  for (auto& x : q.x) x = Vec3(C - x.y(), x.x(), x.z());  // = R x + (C, 0, 0)
  q = wrapped(q);
  const Mat6 Q = voigt_rotation(R);
  // The pattern worked out by hand: σ'xx = σyy, σ'yy = σxx, σ'zz = σzz,
  // σ'yz = σzx, σ'zx = −σyz, σ'xy = −σxy.
  Mat6 Qhand = Mat6::Zero();
  Qhand(0, 1) = Qhand(1, 0) = Qhand(2, 2) = Qhand(3, 4) = 1;
  Qhand(4, 3) = Qhand(5, 5) = -1;
  ASSERT_EQ(Q, Qhand);
  const Mat6 D = run(p, 1.05, kN, kS).D, Dq = run(q, 1.05, kN, kS).D;
  EXPECT_LT(rel(Dq, Q * D * Q.transpose()), 1e-9) << "rotated D =\n" << Dq << "\nexpected =\n" << Q * D * Q.transpose();
  // The cell is anisotropic enough that the test means something: D itself changes.
  EXPECT_GT(rel(Dq, D), 1e-4);
}

// ---------------------------------------------------- inexact solves, energy form

/// D_e from CG + GAMG stopped at relative residual `rtol`.
HomogenizationResult run_iterative(const Packing& p, const char* rtol) {
  test::ScopedOption amg("-pc_type", "gamg");
  test::ScopedOption tol("-ksp_rtol", rtol);
  return run(p, 1.05, kN, kS);
}

// D_e is the energy form x_iᵀ K x_k: its error is the product of two load
// cases' errors, so it falls with the square of the solver's tolerance, where
// the reactions and the Love–Weber average (linear in x) fall with it. The
// reference is the direct (MUMPS Cholesky) solve, exact to rounding.
TEST(InexactSolve, EnergyFormErrorIsQuadraticInTheTolerance) {
  const Packing p = yade(400);
  const Mat6 D = run(p, 1.05, kN, kS).D;
  const HomogenizationResult coarse = run_iterative(p, "1e-4"), fine = run_iterative(p, "1e-6");
  ASSERT_LT(fine.iterations[0], 100) << "GAMG is not in use";
  const double e_coarse = rel(coarse.D, D), e_fine = rel(fine.D, D);
  const double lw_coarse = rel(coarse.D_love_weber, D), lw_fine = rel(fine.D_love_weber, D);
  std::printf("rtol 1e-4: D %.2e, Love–Weber %.2e; 1e-6: D %.2e, Love–Weber %.2e (its %d, %d)\n", e_coarse, lw_coarse,
              e_fine, lw_fine, coarse.iterations[0], fine.iterations[0]);
  // ×100 in the tolerance: ~×10⁴ in the energy form (≥ ×10³ asserted; the
  // linear reactions fall ~×10², measured ×81 for Love–Weber), and at the finer
  // tolerance the energy form is well ahead of the linear average.
  EXPECT_LT(e_fine, 1e-3 * e_coarse);
  EXPECT_LT(e_fine, 0.1 * lw_fine);
  // And at the default tolerance, D_e to the 1e-10 that the parallel tests ask.
  test::ScopedOption amg("-pc_type", "gamg");
  EXPECT_LT(rel(run(p, 1.05, kN, kS).D, D), 1e-10);
}

// ------------------------------------------------------ the problem's own scale

// k_S = 0, a central-force network: the rotations carry no stiffness (their
// diagonal holds only rounding), yet the translations of a jammed packing are
// rigid and D_e is well defined. Against the dense pseudo-inverse Schur
// complement, which drops the rotations with the other null directions.
TEST(Scale, CentralForceNetworkMatchesDenseReference) {
  Model m;
  const HomogenizationResult r = run(yade(100), 1.05, kN, 0.0, &m);
  const DenseReference ref = dense_reference(m);
  std::printf("k_S = 0: E/k_N %.4f nu %.4f, dense nullity %ld, counted %ld\n", r.constants.E_avg / kN,
              r.constants.nu_avg, ref.nullity, r.zero_energy_modes);
  EXPECT_LT(rel(r.D, ref.D), 1e-8) << "PETSc D =\n" << r.D << "\ndense D =\n" << ref.D;
  EXPECT_LT(rel(r.D_love_weber, r.D), 1e-8);
  EXPECT_EQ(r.zero_energy_modes, ref.nullity);  // every rotation, and the translations' own
  // The limit k_S → 0 from above is continuous: k_S/k_N = 1e-12 differs by O(1e-12).
  EXPECT_LT(rel(run(yade(100), 1.05, kN, 1e-12 * kN).D, r.D), 1e-8);
}

// D_e is linear in the stiffness and in a uniform facet area: k_N, k_S scaled
// by 1e-300 (or the area set to 1e-300) scale D_e by the same factor. An
// absolute solver tolerance used to stop CG at once there (D_e = affine bound).
TEST(Scale, TinyStiffnessAndAreaScaleDe) {
  const Packing p = yade(100);
  const HomogenizationResult ref = run(p, 1.05, kN, kS);
  const double s = 1e-300;
  const HomogenizationResult tiny = run(p, 1.05, s * kN, s * kS);
  EXPECT_GT(tiny.iterations[0], 0);
  EXPECT_LT(rel(Mat6(tiny.D / s), ref.D), 1e-8) << "D / 1e-300 =\n" << tiny.D / s << "\nD =\n" << ref.D;
  EXPECT_LT(tiny.love_weber_disagreement, 1e-8);
  auto with_area = [&](double area) {
    ModelInput in = make_input(p, 1.05, kN, kS);
    in.links_rule->area = area;
    return homogenize(build_model(in, PETSC_COMM_WORLD));
  };
  const HomogenizationResult unit_area = with_area(1.0), tiny_area = with_area(s);
  EXPECT_LT(rel(Mat6(tiny_area.D / s), unit_area.D), 1e-8);
}

// A simple cubic cell with k_S = 0 has no shear stiffness at all (π k_S/8):
// refused, naming the shears, instead of reporting ν and E from a singular D_e.
TEST(Scale, SingularDeIsRefusedNamingTheStrain) {
  try {
    run(simple_cubic(3, 1.0), 1.001, kN, 0.0);
    FAIL() << "a D_e without shear stiffness was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("does not carry load in shear ε_yz, shear ε_zx, shear ε_xy (D_e has 3 eigenvalues"),
              std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace linkfem
