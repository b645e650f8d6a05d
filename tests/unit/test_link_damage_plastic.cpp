// LinkDamagePlastic (docs/model.md §5, (33)–(37) with the corrected (34)) against
// closed forms and hand computations; tangents against finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <random>

#include "deck/params.hpp"
#include "deck/record.hpp"
#include "materials/link_damage_plastic.hpp"
#include "material_point_driver.hpp"
#include "registry/material_registry.hpp"

namespace linkfem {
namespace {

using test::MaterialPoint;
using P = LinkDamagePlastic::Params;

// Units: k_N = 1e3, so the tensile strength k_N ε_0 = 0.1; c₀ = 0.05.
const P kBase{1e3, 4e2, 1e-4, 3e-4, 0.05, 0.0};
P with_tanphi(double t) {
  P p = kBase;
  p.tanphi = t;
  return p;
}

// Independent closed form of σ_N under monotonic tension (corrected (34)).
double sigma_n_monotonic(const P& p, double e) {
  if (e <= p.eps0) return p.kn * e;
  return p.kn * p.eps0 * std::exp(-(e - p.eps0) / p.epsf);
}

TEST(LinkDamagePlastic, HistoryNamesAndInitialState) {
  LinkDamagePlastic m(kBase);
  EXPECT_EQ(m.history_names(), (std::vector<std::string>{"kappa", "omega", "eps_sp1", "eps_sp2", "dissipated"}));
  MaterialPoint mp(m);
  EXPECT_EQ(mp.committed(), (std::vector<double>{0, 0, 0, 0, 0}));
  EXPECT_TRUE(m.elastic_stiffness().isApprox(Vec3(1e3, 4e2, 4e2).asDiagonal().toDenseMatrix()));
  EXPECT_FALSE(m.is_linear());
}

TEST(LinkDamagePlastic, MonotonicTensionFollowsClosedForm) {
  LinkDamagePlastic m(kBase);
  MaterialPoint mp(m);
  const int n = 400;
  const double emax = kBase.eps0 + 8 * kBase.epsf;
  for (int i = 1; i <= n; ++i) {
    const double e = emax * i / n;
    const Vec3 s = mp.step(Vec3(e, 0, 0));
    const double ref = sigma_n_monotonic(kBase, e);
    ASSERT_NEAR(s[0], ref, 1e-12 * kBase.kn * kBase.eps0) << "eps_N = " << e;
    EXPECT_EQ(s[1], 0.0);
    EXPECT_EQ(s[2], 0.0);
    EXPECT_DOUBLE_EQ(mp.committed()[0], e);  // κ = largest tensile strain
    EXPECT_NEAR(mp.committed()[1], 1 - ref / (kBase.kn * e), 1e-13);
  }
  // The peak k_N ε_0 sits exactly at ε_0, with ω = 0 there.
  MaterialPoint peak(m);
  EXPECT_DOUBLE_EQ(peak.step(Vec3(kBase.eps0, 0, 0))[0], kBase.kn * kBase.eps0);
  EXPECT_EQ(peak.committed()[1], 0.0);
  // Just beyond, the stress is continuous and decreasing.
  const double e1 = kBase.eps0 * (1 + 1e-9);
  EXPECT_NEAR(peak.step(Vec3(e1, 0, 0))[0], kBase.kn * kBase.eps0, 1e-6 * kBase.kn * kBase.eps0);
  EXPECT_LT(peak.sigma()[0], kBase.kn * kBase.eps0);
}

TEST(LinkDamagePlastic, DamageLawIsWellDefinedForAnyPositiveEps0Epsf) {
  // ω continuous at ε_0, increasing, in [0, 1): for ε_f < ε_0 and ε_f ≫ ε_0 alike.
  for (double ratio : {0.01, 0.5, 1.0, 3.0, 100.0}) {
    P p = kBase;
    p.epsf = ratio * p.eps0;
    LinkDamagePlastic m(p);
    EXPECT_EQ(m.omega_of(p.eps0), 0.0);
    // ω ≈ δ (1 + ε_0/ε_f) at κ = ε_0 (1 + δ): continuous, dω/dκ = (1/ε_0 + 1/ε_f) there.
    EXPECT_NEAR(m.omega_of(p.eps0 * (1 + 1e-12)), 1e-12 * (1 + 1 / ratio), 1e-15 * (1 + 1 / ratio));
    double prev = 0;
    for (int i = 1; i <= 200; ++i) {
      const double kappa = p.eps0 * (1 + 0.05 * i * i);
      const double w = m.omega_of(kappa);
      if (prev < 1 - 1e-9) EXPECT_GT(w, prev) << kappa;  // strictly, until 1 − ω underflows
      EXPECT_GE(w, prev);
      EXPECT_LE(w, 1.0);
      prev = w;
    }
  }
}

TEST(LinkDamagePlastic, FractureEnergyOfMonotonicTension) {
  // ∫σ_N dε_N to complete failure = k_N ε_0²/2 + k_N ε_0 ε_f (integral of the closed form).
  LinkDamagePlastic m(kBase);
  MaterialPoint mp(m);
  const double emax = kBase.eps0 + 40 * kBase.epsf;
  const int n = 200000;
  double work = 0, e_prev = 0, s_prev = 0;
  for (int i = 1; i <= n; ++i) {
    const double e = emax * i / n;
    const double s = mp.step(Vec3(e, 0, 0))[0];
    work += 0.5 * (s + s_prev) * (e - e_prev);
    e_prev = e;
    s_prev = s;
  }
  const double ref = kBase.kn * kBase.eps0 * (0.5 * kBase.eps0 + kBase.epsf);
  EXPECT_NEAR(work, ref, 1e-6 * ref);
}

TEST(LinkDamagePlastic, DissipationEqualsWorkLessStoredEnergy) {
  // Tension to 3 ε_f past the peak, unloading to half of it, reloading to
  // 6 ε_f: at every step the dissipation history equals the trapezoidal work
  // ∫ σ_N dε_N (fine steps) less the energy stored, ½ σ_N ε_N.
  LinkDamagePlastic m(kBase);
  MaterialPoint mp(m);
  const double e1 = kBase.eps0 + 3 * kBase.epsf, e2 = kBase.eps0 + 6 * kBase.epsf;
  std::vector<double> path;
  const int n = 100000;
  for (int i = 1; i <= n; ++i) path.push_back(e1 * i / n);
  for (int i = 1; i <= n / 2; ++i) path.push_back(e1 - 0.5 * e1 * i / (n / 2));
  for (int i = 1; i <= n; ++i) path.push_back(0.5 * e1 + (e2 - 0.5 * e1) * i / n);
  double work = 0, e_prev = 0, s_prev = 0;
  for (size_t k = 0; k < path.size(); ++k) {
    const double e = path[k];
    const double s = mp.step(Vec3(e, 0, 0))[0];
    work += 0.5 * (s + s_prev) * (e - e_prev);
    e_prev = e, s_prev = s;
    if (k % 5000 == 4999) {
      const double ref = work - 0.5 * s * e;
      ASSERT_NEAR(m.dissipation(mp.committed().data()), ref, 1e-6 * kBase.kn * kBase.eps0 * kBase.epsf) << k;
    }
  }
  // Far past the peak: all of k_N ε_0 (ε_0/2 + ε_f).
  EXPECT_NEAR(m.damage_dissipation(kBase.eps0 + 60 * kBase.epsf), kBase.kn * kBase.eps0 * (0.5 * kBase.eps0 + kBase.epsf),
              1e-12 * kBase.kn * kBase.eps0 * kBase.epsf);
  EXPECT_EQ(m.damage_dissipation(0.5 * kBase.eps0), 0.0);
}

TEST(LinkDamagePlastic, SlipDissipatesCohesionTimesSlip) {
  // Shear along S1 in many small steps, then back: the slip work is c₀ times
  // the total plastic slip (no damage, so c = c₀), by hand.
  LinkDamagePlastic m(kBase);
  MaterialPoint mp(m);
  const double ey = kBase.c0 / kBase.ks;  // first yield
  const double emax = 4 * ey;
  for (int i = 1; i <= 1000; ++i) mp.step(Vec3(0, emax * i / 1000, 0));
  const double slip1 = emax - ey;
  EXPECT_NEAR(mp.committed()[2], slip1, 1e-15);
  EXPECT_NEAR(m.dissipation(mp.committed().data()), kBase.c0 * slip1, 1e-12 * kBase.c0 * slip1);
  for (int i = 1; i <= 1000; ++i) mp.step(Vec3(0, emax - 2 * emax * i / 1000, 0));  // to −emax
  const double slip2 = 2 * emax - 2 * ey;  // reverse yield after 2 c₀/k_S of elastic unloading
  EXPECT_NEAR(m.dissipation(mp.committed().data()), kBase.c0 * (slip1 + slip2), 1e-9 * kBase.c0 * slip1);
}

TEST(LinkDamagePlastic, UnloadingGoesToOriginAlongDamagedSecant) {
  LinkDamagePlastic m(kBase);
  MaterialPoint mp(m);
  const double e1 = 3 * kBase.eps0;
  const double s1 = mp.step(Vec3(e1, 0, 0))[0];
  const double secant = s1 / e1;
  EXPECT_LT(secant, kBase.kn);
  for (int i = 20; i >= 0; --i) {  // unload, committing every step
    const double e = e1 * i / 20;
    EXPECT_NEAR(mp.step(Vec3(e, 0, 0))[0], secant * e, 1e-14 * kBase.kn) << e;
    EXPECT_DOUBLE_EQ(mp.committed()[0], e1);  // κ does not change
  }
  EXPECT_EQ(mp.sigma()[0], 0.0);
  for (int i = 1; i <= 20; ++i) {  // reload along the same secant up to κ
    const double e = e1 * i / 20;
    EXPECT_NEAR(mp.step(Vec3(e, 0, 0))[0], secant * e, 1e-14 * kBase.kn);
  }
  // Beyond κ the monotonic curve is rejoined.
  const double e2 = 4 * kBase.eps0;
  EXPECT_NEAR(mp.step(Vec3(e2, 0, 0))[0], sigma_n_monotonic(kBase, e2), 1e-14 * kBase.kn);
}

TEST(LinkDamagePlastic, FullStiffnessInCompressionAfterDamage) {
  LinkDamagePlastic m(kBase);
  MaterialPoint mp(m);
  mp.step(Vec3(5 * kBase.eps0, 0, 0));
  const double omega = mp.committed()[1];
  EXPECT_GT(omega, 0.5);
  for (double e : {-1e-6, -1e-4, -3e-3}) {
    ASSERT_TRUE(mp.evaluate(Vec3(e, 0, 0)));
    EXPECT_DOUBLE_EQ(mp.sigma()[0], kBase.kn * e);
    EXPECT_DOUBLE_EQ(mp.tangent()(0, 0), kBase.kn);
    EXPECT_DOUBLE_EQ(mp.trial()[1], omega);  // compression does not heal or grow damage
    ASSERT_TRUE(mp.evaluate(Vec3(e, 0, 0), TangentKind::Secant));
    EXPECT_DOUBLE_EQ(mp.tangent()(0, 0), kBase.kn);
  }
}

TEST(LinkDamagePlastic, ShearCappedAtCohesionAndFlowsAlongTrialDirection) {
  LinkDamagePlastic m(kBase);
  MaterialPoint mp(m);
  const double a = 0.7;
  const Eigen::Vector2d n(std::cos(a), std::sin(a));
  const double es = 5 * kBase.c0 / kBase.ks;  // trial |σ_S| = 5 c₀
  mp.step(Vec3(0, es * n[0], es * n[1]));
  EXPECT_NEAR(mp.sigma()[1], kBase.c0 * n[0], 1e-15);
  EXPECT_NEAR(mp.sigma()[2], kBase.c0 * n[1], 1e-15);
  EXPECT_EQ(mp.sigma()[0], 0.0);
  // ε_Sp = (|σ_tr| − c₀)/k_S along n = 4 c₀/k_S n.
  const double mag = 4 * kBase.c0 / kBase.ks;
  EXPECT_NEAR(mp.committed()[2], mag * n[0], 1e-18);
  EXPECT_NEAR(mp.committed()[3], mag * n[1], 1e-18);

  // A second step in another direction: the trial stress is k_S(ε_S − ε_Sp), and
  // the plastic increment follows its direction, not the direction of ε_S.
  const Eigen::Vector2d esp0(mp.committed()[2], mp.committed()[3]);
  const Eigen::Vector2d es2(0.0, 6 * kBase.c0 / kBase.ks);
  const Eigen::Vector2d s_tr = kBase.ks * (es2 - esp0);
  ASSERT_GT(s_tr.norm(), kBase.c0);
  const Eigen::Vector2d n2 = s_tr / s_tr.norm();
  mp.step(Vec3(0, es2[0], es2[1]));
  EXPECT_NEAR((mp.sigma().tail<2>() - kBase.c0 * n2).norm(), 0.0, 1e-15);
  const Eigen::Vector2d desp = Eigen::Vector2d(mp.committed()[2], mp.committed()[3]) - esp0;
  EXPECT_NEAR((desp - (s_tr.norm() - kBase.c0) / kBase.ks * n2).norm(), 0.0, 1e-18);
  EXPECT_GT(std::abs(n2.dot(es2.normalized()) - 1), 1e-3);  // the two directions differ

  // Elastic unloading: back to ε_S = ε_Sp gives zero shear stress.
  const Eigen::Vector2d esp(mp.committed()[2], mp.committed()[3]);
  mp.evaluate(Vec3(0, esp[0], esp[1]));
  EXPECT_NEAR(mp.sigma().tail<2>().norm(), 0.0, 1e-15);
  EXPECT_EQ(mp.trial()[2], esp[0]);
}

TEST(LinkDamagePlastic, ShearCapShrinksWithDamageAndGrowsWithCompression) {
  for (double tanphi : {0.0, 0.4}) {
    LinkDamagePlastic m(with_tanphi(tanphi));
    MaterialPoint mp(m);
    mp.step(Vec3(2 * kBase.eps0, 0, 0));
    const double omega = mp.committed()[1];
    ASSERT_GT(omega, 0.1);
    const double es = 100 * kBase.c0 / kBase.ks;  // far beyond any cap
    // (a) cracked and closed: ε_N < 0, σ_N = k_N ε_N; c = c₀(1 − ω) − σ_N tan φ.
    const double eN = -0.5 * kBase.eps0;
    mp.evaluate(Vec3(eN, es, 0));
    const double c_a = kBase.c0 * (1 - omega) - kBase.kn * eN * tanphi;
    EXPECT_NEAR(mp.sigma()[1], c_a, 1e-15);
    EXPECT_NEAR(mp.sigma()[2], 0, 1e-15);
    // (b) open crack on the secant: σ_N = (1 − ω) k_N ε_N, c = c₀(1 − ω) − σ_N tan φ.
    const double eN2 = kBase.eps0;
    mp.evaluate(Vec3(eN2, 0, -es));
    const double c_b = std::max(kBase.c0 * (1 - omega) - (1 - omega) * kBase.kn * eN2 * tanphi, 0.0);
    EXPECT_NEAR(mp.sigma()[2], -c_b, 1e-15);
    EXPECT_NEAR(mp.sigma()[0], (1 - omega) * kBase.kn * eN2, 1e-15);
  }
  // Large tension with friction: the cap is cut to zero (no negative cohesion).
  LinkDamagePlastic m(with_tanphi(2.0));
  MaterialPoint mp(m);
  mp.evaluate(Vec3(kBase.eps0, 1e-3, 1e-3));
  EXPECT_EQ(mp.sigma()[1], 0.0);
  EXPECT_EQ(mp.sigma()[2], 0.0);
  EXPECT_NEAR(mp.trial()[2], 1e-3, 1e-18);
}

// Random states per regime; the consistent tangent must equal the central FD
// derivative of the stress update with the committed history held fixed.
enum class Regime { Elastic, Softening, Unloading, Compression, ShearPlastic, Combined, CapGone };

struct State {
  std::vector<double> committed;
  Vec3 eps;
};

State random_state(const LinkDamagePlastic& m, Regime r, std::mt19937& g) {
  const P& p = m.constants();
  std::uniform_real_distribution<double> u(0, 1);
  const double e0 = p.eps0;
  const bool plastic = r == Regime::ShearPlastic || r == Regime::Combined || r == Regime::CapGone;
  for (;;) {  // rejection: elastic-shear states need a cap safely above zero
    State s;
    s.committed.assign(4, 0.0);
    const double kappa_c = (r == Regime::Elastic) ? e0 * u(g) : e0 * (1.2 + 3 * u(g));
    s.committed[0] = kappa_c;
    s.committed[1] = m.omega_of(kappa_c);
    s.committed[2] = (u(g) - 0.5) * 4 * p.c0 / p.ks;
    s.committed[3] = (u(g) - 0.5) * 4 * p.c0 / p.ks;
    double eN = 0;
    switch (r) {
      case Regime::Elastic: eN = (0.05 + 0.9 * u(g)) * e0; break;  // may pass κ_c, stays < ε_0
      case Regime::Softening:
      case Regime::Combined: eN = kappa_c + e0 * (0.05 + 2 * u(g)); break;
      case Regime::Unloading: eN = kappa_c * (0.05 + 0.9 * u(g)); break;
      case Regime::Compression: eN = -e0 * (0.05 + 3 * u(g)); break;
      case Regime::ShearPlastic: eN = (u(g) < 0.5 ? -1 : 1) * kappa_c * (0.05 + 0.9 * u(g)); break;
      case Regime::CapGone: eN = kappa_c * (0.5 + 0.4 * u(g)); break;
    }
    // The cap of this normal state, by hand: ω of the trial κ, σ_N by (33).
    const double omega = m.omega_of(std::max(kappa_c, eN));
    const double sN = (eN > 0 ? 1 - omega : 1.0) * p.kn * eN;
    const double c = std::max(p.c0 * (1 - omega) - sN * p.tanphi, 0.0);
    if (!plastic && c < 0.02 * p.c0) continue;
    const double a = 2 * M_PI * u(g);
    // Plastic: trial |σ_S| at least 3× the largest cap any state here can have;
    // elastic: at most half of this state's cap.
    const double mag = plastic ? (3 + 5 * u(g)) * (p.c0 + p.tanphi * p.kn * 4 * e0) / p.ks
                               : 0.5 * u(g) * c / p.ks;
    s.eps = Vec3(eN, s.committed[2] + mag * std::cos(a), s.committed[3] + mag * std::sin(a));
    return s;
  }
}

void check_tangent_regime(const P& p, Regime r, const char* name) {
  LinkDamagePlastic m(p);
  std::mt19937 g(12345 + int(r));
  const double h = 1e-4 * p.eps0;  // far below every margin used in random_state
  for (int k = 0; k < 200; ++k) {
    const State s = random_state(m, r, g);
    MaterialPoint mp(m);
    mp.committed_mut() = s.committed;
    ASSERT_TRUE(mp.evaluate(s.eps, TangentKind::Consistent));
    // the state is in the intended regime
    const bool damaging = mp.trial()[0] > s.committed[0] && s.eps[0] > p.eps0;
    const bool flowed = std::abs(mp.trial()[2] - s.committed[2]) + std::abs(mp.trial()[3] - s.committed[3]) > 0;
    const bool want_damage = r == Regime::Softening || r == Regime::Combined;
    const bool want_flow = r == Regime::ShearPlastic || r == Regime::Combined || r == Regime::CapGone;
    ASSERT_EQ(damaging, want_damage) << name << " k=" << k;
    ASSERT_EQ(flowed, want_flow) << name << " k=" << k;
    const Mat3 fd = mp.fd_tangent(s.eps, h);
    const double scale = p.kn;  // entries are O(k_N) or O(c₀/ε_f)
    EXPECT_LT((mp.tangent() - fd).cwiseAbs().maxCoeff(), 1e-6 * scale)
        << name << " k=" << k << "\nconsistent:\n" << mp.tangent() << "\nfd:\n" << fd;
  }
}

TEST(LinkDamagePlastic, ConsistentTangentMatchesFiniteDifferences) {
  for (double tanphi : {0.0, 0.3}) {
    const P p = with_tanphi(tanphi);
    check_tangent_regime(p, Regime::Elastic, "elastic");
    check_tangent_regime(p, Regime::Softening, "softening");
    check_tangent_regime(p, Regime::Unloading, "unloading");
    check_tangent_regime(p, Regime::Compression, "compression");
    check_tangent_regime(p, Regime::ShearPlastic, "shear-plastic");
    check_tangent_regime(p, Regime::Combined, "combined");
  }
  check_tangent_regime(with_tanphi(5.0), Regime::CapGone, "cap-gone");
}

TEST(LinkDamagePlastic, ConsistentTangentCouplesShearToNormalWhenSoftening) {
  // The coupling dσ_S/dε_N = n dc/dε_N must be there (and nonzero) in the combined regime.
  LinkDamagePlastic m(kBase);
  MaterialPoint mp(m);
  ASSERT_TRUE(mp.evaluate(Vec3(2 * kBase.eps0, 1.0, 0.0)));
  const double kappa = 2 * kBase.eps0, omega = m.omega_of(kappa);
  const double dc = -kBase.c0 * (1 - omega) * (1 / kappa + 1 / kBase.epsf);  // hand derivative
  EXPECT_NEAR(mp.tangent()(1, 0), dc, 1e-9 * std::abs(dc));
  EXPECT_EQ(mp.tangent()(2, 0), 0.0);
  EXPECT_NEAR(mp.tangent()(0, 0), -mp.sigma()[0] / kBase.epsf, 1e-12 * kBase.kn);
  EXPECT_EQ(mp.tangent()(0, 1), 0.0);  // no feedback of shear into normal
  EXPECT_NEAR(mp.tangent()(1, 1), 0.0, 1e-15);  // along n the plastic tangent vanishes
  EXPECT_NEAR(mp.tangent()(2, 2), kBase.ks * mp.sigma()[1] / (kBase.ks * 1.0), 1e-12);
}

TEST(LinkDamagePlastic, TangentAtKinksIsTheElasticOrUnloadingSide) {
  LinkDamagePlastic m(kBase);
  const double h = 1e-6 * kBase.eps0;
  {  // at ε_N = ε_0 from the virgin state: the elastic side
    MaterialPoint mp(m);
    mp.evaluate(Vec3(kBase.eps0, 0, 0));
    EXPECT_DOUBLE_EQ(mp.tangent()(0, 0), kBase.kn);
    EXPECT_NEAR(mp.fd_column_backward(Vec3(kBase.eps0, 0, 0), 0, h)[0], kBase.kn, 1e-6 * kBase.kn);
  }
  {  // at ε_N = κ_c > ε_0: the damaged secant (unloading side)
    MaterialPoint mp(m);
    const double e1 = 2.5 * kBase.eps0;
    mp.step(Vec3(e1, 0, 0));
    mp.evaluate(Vec3(e1, 0, 0));
    const double secant = sigma_n_monotonic(kBase, e1) / e1;
    EXPECT_NEAR(mp.tangent()(0, 0), secant, 1e-12 * kBase.kn);
    EXPECT_NEAR(mp.fd_column_backward(Vec3(e1, 0, 0), 0, h)[0], secant, 1e-6 * kBase.kn);
  }
  {  // at ε_N = 0 after damage: the compression side (full k_N)
    MaterialPoint mp(m);
    mp.step(Vec3(2 * kBase.eps0, 0, 0));
    mp.evaluate(Vec3(0, 0, 0));
    EXPECT_DOUBLE_EQ(mp.tangent()(0, 0), kBase.kn);
    EXPECT_EQ(mp.sigma()[0], 0.0);
  }
  {  // on the shear cap |σ_trial| = c exactly: elastic, no flow
    const double es = 0.125;  // with c₀ = k_S es = 50 exactly in floating point
    P p = kBase;
    p.c0 = p.ks * es;
    LinkDamagePlastic m2(p);
    MaterialPoint mp2(m2);
    mp2.evaluate(Vec3(0, es, 0));
    EXPECT_EQ(mp2.trial()[2], 0.0);
    EXPECT_DOUBLE_EQ(mp2.tangent()(1, 1), p.ks);
  }
}

TEST(LinkDamagePlastic, SecantAndElasticTangents) {
  LinkDamagePlastic m(with_tanphi(0.3));
  MaterialPoint mp(m);
  mp.step(Vec3(2 * kBase.eps0, 0, 0));
  const double omega = mp.committed()[1];
  // Open crack, plastic shear: the secant maps (ε_N, ε_S − ε_Sp,committed) to σ.
  const Vec3 eps(1.5 * kBase.eps0, 0.3, -0.2);
  ASSERT_TRUE(mp.evaluate(eps, TangentKind::Secant));
  const Mat3 sec = mp.tangent();
  EXPECT_NEAR(sec(0, 0), (1 - omega) * kBase.kn, 1e-12 * kBase.kn);
  EXPECT_TRUE((mp.sigma() - sec * eps).norm() < 1e-14);
  EXPECT_EQ(sec(1, 1), sec(2, 2));
  EXPECT_EQ(sec(0, 1), 0.0);
  EXPECT_EQ(sec(1, 2), 0.0);
  EXPECT_LT(sec(1, 1), kBase.ks);
  ASSERT_TRUE(mp.evaluate(eps, TangentKind::Elastic));
  EXPECT_TRUE(mp.tangent().isApprox(m.elastic_stiffness()));
  // The tangent kind never changes the stress or the trial history.
  Vec3 s_sec = mp.sigma();
  std::vector<double> t_sec = mp.trial();
  mp.evaluate(eps, TangentKind::Consistent);
  EXPECT_EQ(mp.sigma(), s_sec);
  EXPECT_EQ(mp.trial(), t_sec);
}

TEST(LinkDamagePlastic, EvaluateIsIdempotentAndNeverTouchesCommitted) {
  LinkDamagePlastic m(with_tanphi(0.3));
  MaterialPoint mp(m);
  mp.step(Vec3(1.5 * kBase.eps0, 0.2, 0.1));
  const std::vector<double> before = mp.committed();
  const Vec3 eps(3 * kBase.eps0, -0.4, 0.3);
  mp.evaluate(eps);
  const Vec3 s1 = mp.sigma();
  const std::vector<double> t1 = mp.trial();
  for (int i = 0; i < 5; ++i) {
    mp.evaluate(eps);
    EXPECT_EQ(mp.sigma(), s1);
    EXPECT_EQ(mp.trial(), t1);
  }
  EXPECT_EQ(mp.committed(), before);
}

TEST(LinkDamagePlastic, RollbackDiscardsTrial) {
  LinkDamagePlastic m(kBase);
  MaterialPoint mp(m);
  ASSERT_TRUE(mp.evaluate(Vec3(10 * kBase.eps0, 1.0, 1.0)));  // would damage and flow
  EXPECT_GT(mp.trial()[1], 0.9);
  mp.discard();  // step cut
  const Vec3 eps(0.5 * kBase.eps0, 0.2 * kBase.c0 / kBase.ks, -0.1 * kBase.c0 / kBase.ks);
  ASSERT_TRUE(mp.evaluate(eps));
  EXPECT_TRUE((mp.sigma() - m.elastic_stiffness() * eps).norm() < 1e-15);
  EXPECT_TRUE(mp.tangent().isApprox(m.elastic_stiffness()));
  EXPECT_EQ(mp.trial()[1], 0.0);
  EXPECT_EQ(mp.trial()[2], 0.0);
}

TEST(LinkDamagePlastic, CommittedSequenceGivesPathDependence) {
  LinkDamagePlastic m(kBase);
  const Vec3 target(0.5 * kBase.eps0, 0, 0);
  MaterialPoint direct(m);
  const double s_direct = direct.step(target)[0];
  EXPECT_DOUBLE_EQ(s_direct, kBase.kn * target[0]);
  MaterialPoint path(m);
  path.step(Vec3(2 * kBase.eps0, 0, 0));
  const double s_path = path.step(target)[0];
  const double secant = sigma_n_monotonic(kBase, 2 * kBase.eps0) / (2 * kBase.eps0);
  EXPECT_NEAR(s_path, secant * target[0], 1e-15);
  EXPECT_LT(s_path, 0.5 * s_direct);
  // Without commits the same trial strains leave no trace.
  MaterialPoint uncommitted(m);
  uncommitted.evaluate(Vec3(2 * kBase.eps0, 0, 0));
  uncommitted.evaluate(target);
  EXPECT_DOUBLE_EQ(uncommitted.sigma()[0], s_direct);
  // Shear: out and back leaves a residual stress −c₀ along the first direction.
  MaterialPoint sh(m);
  sh.step(Vec3(0, 3 * kBase.c0 / kBase.ks, 0));
  sh.step(Vec3(0, 0, 0));
  // step 1: trial 3c₀, ε_Sp = 2c₀/k_S; step 2: trial −2c₀, flows back by c₀/k_S.
  EXPECT_NEAR(sh.sigma()[1], -kBase.c0, 1e-15);
  EXPECT_NEAR(sh.committed()[2], kBase.c0 / kBase.ks, 1e-18);
}

TEST(LinkDamagePlastic, NonFiniteStrainIsInadmissible) {
  LinkDamagePlastic m(kBase);
  MaterialPoint mp(m);
  mp.step(Vec3(2 * kBase.eps0, 0.1, 0));
  const std::vector<double> c = mp.committed();
  EXPECT_FALSE(mp.evaluate(Vec3(NAN, 0, 0)));
  EXPECT_FALSE(mp.evaluate(Vec3(0, INFINITY, 0)));
  EXPECT_FALSE(mp.evaluate(Vec3(0, 0, -INFINITY)));
  EXPECT_EQ(mp.trial(), c);
  EXPECT_EQ(mp.committed(), c);
  EXPECT_TRUE(mp.sigma().allFinite());
  // Huge but finite strains are admissible: total damage, no overflow.
  EXPECT_TRUE(mp.evaluate(Vec3(1e300, 1e300, -1e300)));
  EXPECT_TRUE(mp.sigma().allFinite());
  EXPECT_EQ(mp.sigma()[0], 0.0);
  EXPECT_EQ(mp.trial()[1], 1.0);
}

TEST(LinkDamagePlastic, PlainConstructorRejectsBadConstants) {
  auto make = [](auto edit) {
    P p = kBase;
    edit(p);
    return LinkDamagePlastic(p);
  };
  EXPECT_THROW(make([](P& p) { p.kn = 0; }), std::invalid_argument);
  EXPECT_THROW(make([](P& p) { p.ks = -1; }), std::invalid_argument);
  EXPECT_THROW(make([](P& p) { p.eps0 = 0; }), std::invalid_argument);
  EXPECT_THROW(make([](P& p) { p.epsf = -1e-4; }), std::invalid_argument);
  EXPECT_THROW(make([](P& p) { p.c0 = -1; }), std::invalid_argument);
  EXPECT_THROW(make([](P& p) { p.tanphi = NAN; }), std::invalid_argument);
  EXPECT_NO_THROW(make([](P& p) { p.ks = 0; p.c0 = 0; }));
}

TEST(LinkDamagePlastic, ZeroShearStiffnessNeverFlows) {
  P p = kBase;
  p.ks = 0;
  LinkDamagePlastic m(p);
  MaterialPoint mp(m);
  ASSERT_TRUE(mp.evaluate(Vec3(0, 5, 5)));
  EXPECT_EQ(mp.sigma()[1], 0.0);
  EXPECT_EQ(mp.trial()[2], 0.0);
  EXPECT_TRUE(mp.tangent().allFinite());
}

TEST(LinkDamagePlastic, IsRegistered) {
  const MaterialFactory* f = MaterialRegistry::instance().find("LinkDamagePlastic");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->origin, "built-in");
  const ParamSpec spec = f->params();
  for (const char* name : {"kn", "ks", "eps0", "epsf", "c0", "tanphi"}) EXPECT_NE(spec.find(name), nullptr) << name;
  EXPECT_TRUE(spec.find("kn")->required);
  EXPECT_FALSE(spec.find("tanphi")->required);
  EXPECT_EQ(spec.find("tanphi")->default_numbers, std::vector<double>{0.0});
}

// Build through the registry from deck text: the same numbers as the plain constructor.
ParamValues parse_material(const std::string& text) {
  const std::vector<Record> recs = tokenize_deck(text, "test.in");
  static ParamSpec spec;  // spec_for must return a reference that outlives the call
  const auto spec_for = [](const Token& type) -> const ParamSpec& {
    const MaterialFactory* f = MaterialRegistry::instance().find(type.text);
    if (!f) throw InputError(type.loc, "unknown material '" + type.text + "'");
    spec = f->params();
    return spec;
  };
  RecordShape shape;
  shape.id = true;
  shape.type = true;
  return parse_record(recs.at(0), shape, spec_for);
}

TEST(LinkDamagePlastic, BuiltFromDeckThroughRegistry) {
  const ParamValues v = parse_material(
      "Material 1 LinkDamagePlastic kn 1e3 ks 400 eps0 1e-4 epsf 3e-4 c0 0.05\n");
  const MaterialFactory* f = MaterialRegistry::instance().find("LinkDamagePlastic");
  ASSERT_NE(f, nullptr);
  const std::unique_ptr<LinkMaterial> from_deck = f->make(v);
  const LinkDamagePlastic plain(kBase);
  MaterialPoint a(*from_deck), b(plain);
  for (const Vec3& e : {Vec3(2e-4, 0.3, 0.1), Vec3(-1e-4, -0.2, 0.4), Vec3(5e-5, 0, 0)}) {
    a.step(e);
    b.step(e);
    EXPECT_EQ(a.sigma(), b.sigma());
    EXPECT_EQ(a.committed(), b.committed());
  }
  EXPECT_THROW(parse_material("Material 1 LinkDamagePlastic kn 1e3 ks 400 eps0 1e-4 epsf -3e-4 c0 0.05\n"),
               InputError);
  EXPECT_THROW(parse_material("Material 1 LinkDamagePlastic kn 1e3 ks 400 eps0 1e-4 espf 3e-4 c0 0.05\n"),
               InputError);
  EXPECT_THROW(parse_material("Material 1 LinkDamagePlastic kn 1e3 ks 400 epsf 3e-4 c0 0.05\n"), InputError);
}

}  // namespace
}  // namespace linkfem
