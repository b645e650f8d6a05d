#include "materials/link_damage_plastic.hpp"

#include <cmath>
#include <stdexcept>

#include "registry/material_registry.hpp"

namespace linkfem {

// Why no cross-parameter check: for every ε_0 > 0 and ε_f > 0 the corrected law
// (34) is well defined: ω(ε_0) = 0 (continuous), dω/dκ = (1 − ω)(1/κ + 1/ε_f) > 0
// and 0 ≤ ω < 1, so σ_N = k_N ε_0 exp(−(κ − ε_0)/ε_f) falls monotonically from
// the peak. The printed (34) needed ε_f vs ε_0 conditions; this form does not.
// The single-parameter ranges below are therefore all the validation there is.
ParamSpec LinkDamagePlastic::params() {
  ParamSpec s;
  s.real("kn", "normal stiffness k_N (stress per unit strain)").required().positive();
  s.real("ks", "shear stiffness k_S (stress per unit strain)").required().min(0.0);
  s.real("eps0", "elastic limit strain epsilon_0 (peak normal stress k_N eps0)").required().positive();
  s.real("epsf", "softening strain scale epsilon_f of the exponential law (34)").required().positive();
  s.real("c0", "shear cohesion c0 of the undamaged link (stress units)").required().min(0.0);
  s.real("tanphi", "friction coefficient tan(phi) of the Mohr-Coulomb cap (0: the study's case)")
      .min(0.0)
      .value(0.0);
  return s;
}

LinkDamagePlastic::LinkDamagePlastic(const ParamValues& p)
    : p_{p.real("kn"), p.real("ks"), p.real("eps0"), p.real("epsf"), p.real("c0"), p.real("tanphi")} {}

LinkDamagePlastic::LinkDamagePlastic(const Params& p) : p_(p) {
  auto bad = [](const char* what) { throw std::invalid_argument(std::string("LinkDamagePlastic: ") + what); };
  if (!(p.kn > 0) || !std::isfinite(p.kn)) bad("kn must be finite and > 0");
  if (!(p.ks >= 0) || !std::isfinite(p.ks)) bad("ks must be finite and >= 0");
  if (!(p.eps0 > 0) || !std::isfinite(p.eps0)) bad("eps0 must be finite and > 0");
  if (!(p.epsf > 0) || !std::isfinite(p.epsf)) bad("epsf must be finite and > 0");
  if (!(p.c0 >= 0) || !std::isfinite(p.c0)) bad("c0 must be finite and >= 0");
  if (!(p.tanphi >= 0) || !std::isfinite(p.tanphi)) bad("tanphi must be finite and >= 0");
}

std::vector<std::string> LinkDamagePlastic::history_names() const {
  return {"kappa", "omega", "eps_sp1", "eps_sp2", "dissipated"};
}

Mat3 LinkDamagePlastic::elastic_stiffness() const { return Vec3(p_.kn, p_.ks, p_.ks).asDiagonal(); }

double LinkDamagePlastic::omega_of(double kappa) const {
  if (kappa <= p_.eps0) return 0.0;
  return 1.0 - (p_.eps0 / kappa) * std::exp(-(kappa - p_.eps0) / p_.epsf);
}

double LinkDamagePlastic::damage_dissipation(double kappa) const {
  if (kappa <= p_.eps0) return 0.0;
  const double decay = std::exp(-(kappa - p_.eps0) / p_.epsf);
  return p_.kn * p_.eps0 * (0.5 * p_.eps0 + p_.epsf * (1 - decay) - 0.5 * kappa * decay);
}

bool LinkDamagePlastic::reject(const double* committed, double* trial, Vec3& sigma, Mat3& tangent) const {
  for (int i = 0; i < kSlots; ++i) trial[i] = committed[i];
  sigma.setZero();
  tangent = elastic_stiffness();
  return false;
}

// At a kink the update takes the elastic / unloading branch: damage grows only
// when ε_N > κ_committed strictly and ε_N > ε_0, plastic flow happens only when
// |σ_trial| > c strictly. The consistent tangent is the derivative of the branch
// the update took, so at a kink it is the one-sided derivative from the
// elastic / unloading side (σ itself is continuous across every kink).
bool LinkDamagePlastic::evaluate(const Vec3& eps, const double* committed, double* trial,
                                 const LinkInfo&, TangentKind kind, Vec3& sigma,
                                 Mat3& tangent) const {
  if (!eps.allFinite()) return reject(committed, trial, sigma, tangent);
  const double kn = p_.kn, ks = p_.ks;
  const double eN = eps[0];

  // Normal direction, (33)–(34). κ only grows with tensile strain.
  const double kappa_c = committed[kKappa];
  const bool loading = eN > kappa_c && eN > p_.eps0;  // on the softening branch
  const double kappa = eN > kappa_c ? eN : kappa_c;
  const double omega = omega_of(kappa);
  const bool tension = eN > 0;  // H(ε_N); at ε_N = 0 σ_N = 0 either way
  double sN, dsN_deN, domega_deN = 0;
  if (!tension) {  // crack closed: full stiffness (damage inactive)
    sN = kn * eN;
    dsN_deN = kn;
  } else if (loading) {  // σ_N = k_N ε_0 exp(−(κ − ε_0)/ε_f), κ = ε_N
    sN = (1 - omega) * kn * eN;
    dsN_deN = -sN / p_.epsf;
    domega_deN = (1 - omega) * (1 / kappa + 1 / p_.epsf);
  } else {  // elastic, or un/reloading along the damaged secant to the origin
    sN = (1 - omega) * kn * eN;
    dsN_deN = (1 - omega) * kn;
  }

  // Shear, (35)–(37): cap c = max(c₀(1 − ω) − σ_N tan φ, 0), return along the trial direction.
  const double c_raw = p_.c0 * (1 - omega) - sN * p_.tanphi;
  const double c = c_raw > 0 ? c_raw : 0.0;
  const double dc_deN = c_raw > 0 ? -p_.c0 * domega_deN - p_.tanphi * dsN_deN : 0.0;
  const Eigen::Vector2d esp_c(committed[kEpsSp1], committed[kEpsSp2]);
  const Eigen::Vector2d s_tr = ks * (Eigen::Vector2d(eps[1], eps[2]) - esp_c);
  const double s_tr_norm = std::hypot(s_tr[0], s_tr[1]);  // no overflow for huge finite strains
  const bool plastic = s_tr_norm > c;  // c ≥ 0, so s_tr_norm > 0 here
  Eigen::Vector2d sS = s_tr, esp = esp_c, n = Eigen::Vector2d::Zero();
  if (plastic) {
    n = s_tr / s_tr_norm;
    sS = c * n;
    esp = esp_c + (s_tr_norm - c) / ks * n;  // ks > 0 here, since s_tr ≠ 0
  }

  sigma = Vec3(sN, sS[0], sS[1]);
  if (!sigma.allFinite() || !esp.allFinite())  // a finite strain whose k ε overflowed
    return reject(committed, trial, sigma, tangent);
  trial[kKappa] = kappa;
  trial[kOmega] = omega;
  trial[kEpsSp1] = esp[0];
  trial[kEpsSp2] = esp[1];
  // Slip on the cap dissipates c |Δε_Sp| (σ_S = c n is parallel to the flow).
  trial[kDissipated] = committed[kDissipated] + damage_dissipation(kappa) - damage_dissipation(kappa_c) +
                       (plastic ? c * (s_tr_norm - c) / ks : 0.0);

  switch (kind) {
    case TangentKind::Elastic:
      tangent = elastic_stiffness();
      break;
    case TangentKind::Secant: {
      // Normal: the damaged secant (1 − ω H) k_N. Shear: k_S scaled by c/|σ_trial|
      // when plastic, so that the secant maps the trial elastic strain to σ_S.
      const double kN_sec = tension ? (1 - omega) * kn : kn;
      const double kS_sec = plastic ? ks * c / s_tr_norm : ks;
      tangent = Vec3(kN_sec, kS_sec, kS_sec).asDiagonal();
      break;
    }
    case TangentKind::Consistent: {
      tangent.setZero();
      tangent(0, 0) = dsN_deN;
      if (plastic) {
        // σ_S = c(ε_N) n(ε_S): dσ_S/dε_S = (k_S c/|σ_tr|)(I − n nᵀ), dσ_S/dε_N = n dc/dε_N.
        const Eigen::Matrix2d P = Eigen::Matrix2d::Identity() - n * n.transpose();
        tangent.block<2, 2>(1, 1) = (ks * c / s_tr_norm) * P;
        tangent.block<2, 1>(1, 0) = n * dc_deN;
      } else {
        tangent(1, 1) = ks;
        tangent(2, 2) = ks;
      }
      break;
    }
  }
  return true;
}

// IMPL-EX (docs/validation.md "IMPL-EX"): κ̃ = κ_n + r (κ_n − κ_{n−1}) ≥ κ_n, since κ
// never decreases and r ≥ 0; ω of κ̃ through the corrected law (34) rather than
// ω extrapolated itself, which keeps ω̃ < 1. The plastic shear strain is
// extrapolated the same way, so σ is linear in ε on each side of ε_N = 0.
bool LinkDamagePlastic::evaluate_extrapolated(const Vec3& eps, const double* committed, const double* previous,
                                              double ratio, double* trial, const LinkInfo& link, Vec3& sigma,
                                              Mat3& tangent) const {
  Vec3 s_implicit;
  Mat3 d_implicit;
  if (!evaluate(eps, committed, trial, link, TangentKind::Elastic, s_implicit, d_implicit))
    return reject(committed, trial, sigma, tangent);
  auto extrapolated = [&](Slot k) { return committed[k] + ratio * (committed[k] - previous[k]); };
  const double omega = omega_of(extrapolated(kKappa));
  const double kN = eps[0] > 0 ? (1 - omega) * p_.kn : p_.kn;
  sigma = Vec3(kN * eps[0], p_.ks * (eps[1] - extrapolated(kEpsSp1)), p_.ks * (eps[2] - extrapolated(kEpsSp2)));
  tangent = Vec3(kN, p_.ks, p_.ks).asDiagonal();
  if (!sigma.allFinite()) return reject(committed, trial, sigma, tangent);
  return true;
}

LINKFEM_REGISTER_MATERIAL(LinkDamagePlastic, "LinkDamagePlastic");

}  // namespace linkfem
