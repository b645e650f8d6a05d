// `Links ... geometry power` end to end (docs/derivations.md, "Power diagram:
// closure and the uniform strain"): with k_S = k_N a uniform strain is the
// exact solution for any packing, so D_e is k_N times the identity in the
// tensor sense (E = k_N, ν = 0) and equals the affine bound (no fluctuation),
// to round-off; the simple cubic and FCC cells have their closed forms; and a link with its
// facet off the midpoint still has no jump under a rigid motion.
#include <cmath>

#include "analysis/homogenization.hpp"
#include "elements/particle_link.hpp"
#include "model/build_model.hpp"
#include "packing/generator.hpp"
#include "cell_fixtures.hpp"
#include "petsc_test_main.hpp"

namespace linkfem {
namespace {

using test::make_input;
using test::rel;

HomogenizationResult run_power(const Packing& p, double kn, double ks, Model* keep = nullptr) {
  ModelInput in = make_input(p, 1.0, kn, ks);
  in.links_rule->geometry = "power";
  Model m = build_model(in, PETSC_COMM_WORLD);
  HomogenizationResult r = homogenize(m);
  if (keep) *keep = std::move(m);
  return r;
}

Packing generated(const char* radii, int n, std::uint64_t seed) {
  GeneratorOptions o;
  o.n = n;
  o.seed = seed;
  o.radii = parse_radii_spec(radii, "test");
  return generate_packing(o);
}

TEST(PowerGeometry, UniformStrainIsExactWithEqualStiffnesses) {
  const double kn = 3.0;
  // σ = k_N ε with engineering shears: D = k_N diag(1, 1, 1, ½, ½, ½).
  Mat6 expect = Mat6::Zero();
  for (int i = 0; i < 3; ++i) expect(i, i) = kn, expect(3 + i, 3 + i) = 0.5 * kn;
  for (const auto& [radii, seed] : {std::pair{"equal", 1}, {"fuller 1 4", 2}, {"uniform 0.5 1", 3}}) {
    SCOPED_TRACE(radii);
    const Packing p = generated(radii, 200, seed);
    Model m;
    const HomogenizationResult r = run_power(p, kn, kn, &m);
    EXPECT_LT(rel(r.D, expect), 1e-9) << "D_e =\n" << r.D;
    EXPECT_LT(rel(r.D_affine, expect), 1e-12);  // Σ A L n⊗n = V I
    EXPECT_NEAR(r.constants.E_avg, kn, 1e-9 * kn);
    EXPECT_NEAR(r.constants.nu_avg, 0, 1e-9);
    EXPECT_EQ(m.stats.n_rattlers, 0);  // every power cell has at least 4 faces
  }
}

TEST(PowerGeometry, SimpleCubicClosedForm) {
  // The power faces of a simple cubic cell are the cube faces a² (a = 2R), so
  // the closed form of docs/derivations.md holds with A/a² = 1 in place of
  // π/4: D_e = diag(k_N ×3, k_S/2 ×3).
  const double kn = 2.0, ks = 0.6;
  Model m;
  const HomogenizationResult r = run_power(test::simple_cubic(3, 1.0), kn, ks, &m);
  const Mat6 expect = test::simple_cubic_closed_form(kn, ks) * (4 / M_PI);
  EXPECT_LT(rel(r.D, expect), 1e-10) << "D_e =\n" << r.D;
  EXPECT_EQ(m.stats.n_links, 3 * 27);
}

TEST(PowerGeometry, FccClosedForm) {
  // docs/derivations.md, "Lattices": D11 = (k_N + k_S)/2, D12 = (k_N − k_S)/4,
  // D44 = (k_N + k_S)/4 (engineering shear), the uniform strain being exact.
  const double kn = 2.0, ks = 0.6, a = 2 * std::sqrt(2.0);
  Packing p;
  p.cell = Vec3::Constant(3 * a);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (const Vec3 b : {Vec3(0.25, 0.25, 0.25), Vec3(0.75, 0.75, 0.25), Vec3(0.75, 0.25, 0.75),
                             Vec3(0.25, 0.75, 0.75)}) {
          p.x.push_back((Vec3(i, j, k) + b) * a);
          p.r.push_back(1.0);
        }
  const HomogenizationResult r = run_power(p, kn, ks);
  Mat6 expect = Mat6::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) expect(i, j) = i == j ? (kn + ks) / 2 : (kn - ks) / 4;
    expect(3 + i, 3 + i) = (kn + ks) / 4;
  }
  EXPECT_LT(rel(r.D, expect), 1e-10) << "D_e =\n" << r.D;
}

TEST(PowerGeometry, SoftShearStaysBelowTheAffineBound) {
  // With k_S < k_N the uniform strain is no longer the solution: D_e falls
  // below the affine bound (21) and ν > 0 (a check that the exact case above
  // is not exact by construction).
  const Packing p = generated("fuller 1 4", 200, 2);
  const HomogenizationResult r = run_power(p, 1.0, 0.3);
  EXPECT_LT(r.D.trace(), r.D_affine.trace() * (1 - 1e-3));
  EXPECT_GT(r.constants.nu_avg, 0.05);
}

TEST(PowerGeometry, OffCentreFacetHasNoJumpUnderRigidMotion) {
  const Vec3 branch(1.3, -0.4, 0.7), facet(0.5, 0.2, -0.1), t(0.3, -0.2, 0.5), w(0.02, -0.05, 0.04);
  const ParticleLink l(0, 1, branch, 0.8, facet);
  Vec12 d;
  // u_p = t + ω × x_p with x_i = 0, x_j' = branch; φ = ω.
  d << t, w, t + w.cross(branch), w;
  EXPECT_LT(l.jump(d).norm(), 1e-15);
  EXPECT_LT((l.B() * d).norm(), 1e-15);
  EXPECT_EQ(l.facet_point(), facet);
  // The facet at the midpoint given explicitly is the model's link.
  const ParticleLink mid(0, 1, branch, 0.8), given(0, 1, branch, 0.8, 0.5 * branch);
  EXPECT_LT((mid.B() - given.B()).norm(), 1e-15);
}

}  // namespace
}  // namespace linkfem
