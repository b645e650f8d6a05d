// IMPL-EX stress update of LinkDamagePlastic (docs/validation.md "IMPL-EX") against
// hand-extrapolated histories and the closed form of monotonic tension, and the
// history store's previous step that it extrapolates from.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "materials/link_damage_plastic.hpp"
#include "materials/link_elastic.hpp"

namespace linkfem {
namespace {

using P = LinkDamagePlastic::Params;
const P kBase{1e3, 4e2, 1e-4, 3e-4, 0.05, 0.0};
const LinkInfo kInfo{1.0, 1.0};

// ω(κ) of the corrected (34), written out independently of omega_of().
double omega_hand(const P& p, double kappa) {
  return kappa <= p.eps0 ? 0.0 : 1.0 - p.eps0 / kappa * std::exp(-(kappa - p.eps0) / p.epsf);
}

struct Extrapolated {
  Vec3 sigma;
  Mat3 tangent;
  std::vector<double> trial;
};
Extrapolated extrapolated(const LinkMaterial& m, const Vec3& eps, const std::vector<double>& committed,
                          const std::vector<double>& previous, double ratio) {
  Extrapolated e{Vec3::Zero(), Mat3::Zero(), std::vector<double>(committed.size())};
  EXPECT_TRUE(m.evaluate_extrapolated(eps, committed.data(), previous.data(), ratio, e.trial.data(), kInfo, e.sigma,
                                      e.tangent));
  return e;
}

TEST(Implex, StressOfTheHandExtrapolatedHistory) {
  LinkDamagePlastic m(kBase);
  // κ went 1.5 ε_0 → 2 ε_0 and ε_Sp (1e-5, −2e-5) → (3e-5, −1e-5) in the last step.
  const std::vector<double> prev{1.5e-4, omega_hand(kBase, 1.5e-4), 1e-5, -2e-5, 0};
  const std::vector<double> comm{2.0e-4, omega_hand(kBase, 2.0e-4), 3e-5, -1e-5, 0};
  const double r = 0.5;  // this step is half the last one
  const double kappa = 2.0e-4 + r * 0.5e-4, sp1 = 3e-5 + r * 2e-5, sp2 = -1e-5 + r * 1e-5;
  const double kn = (1 - omega_hand(kBase, kappa)) * kBase.kn;

  const Vec3 tension(1.2e-4, 7e-5, -4e-5);
  Extrapolated e = extrapolated(m, tension, comm, prev, r);
  EXPECT_NEAR(e.sigma[0], kn * 1.2e-4, 1e-13);
  EXPECT_NEAR(e.sigma[1], kBase.ks * (7e-5 - sp1), 1e-15);
  EXPECT_NEAR(e.sigma[2], kBase.ks * (-4e-5 - sp2), 1e-15);
  EXPECT_TRUE(e.tangent.isApprox(Vec3(kn, kBase.ks, kBase.ks).asDiagonal().toDenseMatrix(), 1e-12));
  // σ is linear in ε for the fixed extrapolated history: σ = tangent · (ε − ε̃_p).
  EXPECT_LT((e.sigma - e.tangent * (tension - Vec3(0, sp1, sp2))).norm(), 1e-15);

  // The trial history is the implicit update of evaluate(), whatever the ratio.
  std::vector<double> trial(m.history_size());
  Vec3 s;
  Mat3 d;
  ASSERT_TRUE(m.evaluate(tension, comm.data(), trial.data(), kInfo, TangentKind::Consistent, s, d));
  EXPECT_EQ(e.trial, trial);
  EXPECT_EQ(extrapolated(m, tension, comm, prev, 3.0).trial, trial);

  // A closed crack carries the full normal stiffness; ratio 0 uses the committed history.
  Extrapolated c = extrapolated(m, Vec3(-2e-4, 0, 0), comm, prev, r);
  EXPECT_DOUBLE_EQ(c.sigma[0], -2e-4 * kBase.kn);
  EXPECT_DOUBLE_EQ(c.tangent(0, 0), kBase.kn);
  Extrapolated z = extrapolated(m, tension, comm, prev, 0.0);
  EXPECT_NEAR(z.sigma[0], (1 - comm[1]) * kBase.kn * 1.2e-4, 1e-13);
  EXPECT_NEAR(z.sigma[1], kBase.ks * (7e-5 - 3e-5), 1e-15);
}

TEST(Implex, NonFiniteStrainIsInadmissible) {
  LinkDamagePlastic m(kBase);
  const std::vector<double> h{2e-4, omega_hand(kBase, 2e-4), 0, 0, 0};
  std::vector<double> trial(m.history_size(), -1.0);
  Vec3 s;
  Mat3 d;
  EXPECT_FALSE(m.evaluate_extrapolated(Vec3(NAN, 0, 0), h.data(), h.data(), 1.0, trial.data(), kInfo, s, d));
  EXPECT_EQ(trial, h);
  EXPECT_EQ(s, Vec3::Zero());
}

// Monotonic tension of one link along ε(t) = ε_max t^q, t ∈ [0, 1] in equal steps:
// the largest error of the IMPL-EX σ_N against the closed form, over k_N ε_0.
// Under a prescribed strain the history is implicit again after every step, so
// the only error is one step's extrapolation of κ = ε: κ̃ − ε_{n+1} = −ε'' Δt² + …
double implex_tension_error(const P& p, int steps, double q) {
  LinkDamagePlastic m(p);
  const double emax = p.eps0 + 6 * p.epsf;
  std::vector<double> prev(m.history_size(), 0.0), comm(m.history_size(), 0.0);
  double worst = 0;
  for (int i = 1; i <= steps; ++i) {
    const double eps = emax * std::pow(double(i) / steps, q);
    Extrapolated e = extrapolated(m, Vec3(eps, 0, 0), comm, prev, i == 1 ? 0.0 : 1.0);
    const double exact = eps <= p.eps0 ? p.kn * eps : p.kn * p.eps0 * std::exp(-(eps - p.eps0) / p.epsf);
    worst = std::max(worst, std::abs(e.sigma[0] - exact));
    prev = comm;
    comm = e.trial;
  }
  return worst / (p.kn * p.eps0);
}

TEST(Implex, ExactForEqualStrainStepsInMonotonicTension) {
  // κ grows by the same Δε every step, so the extrapolated κ̃ is the new strain.
  EXPECT_LT(implex_tension_error(kBase, 100, 1.0), 1e-12);
}

TEST(Implex, SecondOrderLocalErrorAlongACurvedStrainPath) {
  const double e1 = implex_tension_error(kBase, 100, 2.0), e2 = implex_tension_error(kBase, 200, 2.0),
               e4 = implex_tension_error(kBase, 400, 2.0);
  EXPECT_GT(e1, 1e-4);  // the scheme does lag
  EXPECT_NEAR(e1 / e2, 4.0, 0.6);
  EXPECT_NEAR(e2 / e4, 4.0, 0.6);
}

TEST(Implex, ElasticAndExtrapolatingMaterialsSayTheyCan) {
  EXPECT_TRUE(LinkElastic(1.0, 0.25).supports_extrapolation());
  EXPECT_TRUE(LinkDamagePlastic(kBase).supports_extrapolation());
  // LinkElastic (no history) gives its ordinary stress through the default.
  LinkElastic el(2.0, 0.5);
  Vec3 s;
  Mat3 d;
  ASSERT_TRUE(el.evaluate_extrapolated(Vec3(1, 2, 3), nullptr, nullptr, 1.0, nullptr, kInfo, s, d));
  EXPECT_TRUE(s.isApprox(Vec3(2, 1, 1.5)));
}

}  // namespace
}  // namespace linkfem
