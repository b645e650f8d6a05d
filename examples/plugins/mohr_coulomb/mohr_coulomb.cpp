// An out-of-tree link material: Mohr–Coulomb shear with the study's tension
// damage (docs/model.md §5). Built as its own CMake project against an installed
// LinkFEM (see CMakeLists.txt here and docs/writing-a-material.md) and loaded
// by a deck with `Plugin "libmohr_coulomb.so"`.
//
// Normal direction, (33) with the continuous law (34):
//   σ_N = [1 − ω H(ε_N)] k_N ε_N,  ω = 1 − (ε_0/κ) exp(−(κ − ε_0)/ε_f) for κ > ε_0,
//   κ = the largest tensile ε_N reached.
// Shear, (35)–(37) with a Mohr–Coulomb cap:
//   |σ_S| ≤ c,  c = c₀ (1 − ω) + μ max(−σ_N, 0),
//   return mapping along the trial stress, ε̇_Sp ∥ σ_S (non-associated: no dilatancy).
// Compression raises the shear strength by μ per unit of normal pressure;
// tension does not lower it below the damaged cohesion.
#include <algorithm>
#include <cmath>

#include "registry/plugin_api.hpp"

namespace {

using linkfem::Mat3;
using linkfem::Vec3;

class MohrCoulombDamage : public linkfem::LinkMaterial {
 public:
  /// The deck record, declared once and validated by LinkFEM before the
  /// constructor runs: every value below is in range.
  static linkfem::ParamSpec params() {
    linkfem::ParamSpec s;
    s.real("kn", "normal stiffness k_N (stress per unit strain)").required().positive();
    s.real("ks", "shear stiffness k_S (stress per unit strain)").required().positive();
    s.real("eps0", "elastic limit strain epsilon_0 in tension").required().positive();
    s.real("epsf", "softening strain scale epsilon_f of the exponential damage law").required().positive();
    s.real("c0", "cohesion c0 of the undamaged link (stress units)").required().min(0.0);
    s.real("mu", "friction coefficient mu: strength c0(1-omega) + mu*max(-sigma_N, 0)").required().min(0.0);
    return s;
  }

  explicit MohrCoulombDamage(const linkfem::ParamValues& p)
      : kn_(p.real("kn")),
        ks_(p.real("ks")),
        eps0_(p.real("eps0")),
        epsf_(p.real("epsf")),
        c0_(p.real("c0")),
        mu_(p.real("mu")) {}

  /// Stored per link by LinkFEM (committed and trial), written to output and
  /// restart files under these names.
  std::vector<std::string> history_names() const override {
    return {"kappa", "omega", "eps_sp1", "eps_sp2", "dissipated"};
  }

  Mat3 elastic_stiffness() const override { return Vec3(kn_, ks_, ks_).asDiagonal(); }

  /// What LinkFEM's analyses and writers read of the history (damage counts,
  /// dissipation control, the separated end; the recoverable energy).
  double damage(const double* h) const override { return h[1]; }
  Vec3 inelastic_strain(const double* h) const override { return Vec3(0.0, h[2], h[3]); }
  /// Energy dissipated per link volume (damage and slip), the fracture energy LinkFEM sums.
  double dissipation(const double* h) const override { return h[4]; }

  /// ∫ ½ k_N κ² dω of the exponential law up to κ (the area under the
  /// softening curve less the energy still stored at κ).
  double damage_dissipation(double kappa) const {
    if (kappa <= eps0_) return 0.0;
    const double decay = std::exp(-(kappa - eps0_) / epsf_);
    return kn_ * eps0_ * (0.5 * eps0_ + epsf_ * (1 - decay) - 0.5 * kappa * decay);
  }

  bool evaluate(const Vec3& eps, const double* committed, double* trial, const linkfem::LinkInfo&,
                linkfem::TangentKind kind, Vec3& sigma, Mat3& tangent) const override {
    auto reject = [&] {  // inadmissible: LinkFEM cuts the step
      for (int i = 0; i < 5; ++i) trial[i] = committed[i];
      sigma.setZero();
      tangent = elastic_stiffness();
      return false;
    };
    if (!eps.allFinite()) return reject();
    // Normal: damage grows only on tensile loading beyond ε_0 and the largest ε_N so far.
    const double eN = eps[0];
    const double kappa = std::max(eN, committed[0]);
    const bool softening = eN > committed[0] && eN > eps0_;
    const double omega = kappa > eps0_ ? 1.0 - eps0_ / kappa * std::exp(-(kappa - eps0_) / epsf_) : 0.0;
    double sN = kn_ * eN, dsN = kn_, domega = 0;
    if (eN > 0) {
      sN = (1 - omega) * kn_ * eN;
      if (softening) {  // σ_N = k_N ε_0 exp(−(ε_N − ε_0)/ε_f)
        dsN = -sN / epsf_;
        domega = (1 - omega) * (1 / kappa + 1 / epsf_);
      } else {
        dsN = (1 - omega) * kn_;
      }
    }

    // Shear: Mohr–Coulomb cap, radial return from the committed plastic strain.
    const double pressure = std::max(-sN, 0.0);
    const double c = c0_ * (1 - omega) + mu_ * pressure;
    const double dc = -c0_ * domega + (sN < 0 ? -mu_ * dsN : 0.0);
    const Eigen::Vector2d sp_c(committed[2], committed[3]);
    const Eigen::Vector2d s_trial = ks_ * (Eigen::Vector2d(eps[1], eps[2]) - sp_c);
    const double t = std::hypot(s_trial[0], s_trial[1]);
    const bool yielding = t > c;
    Eigen::Vector2d sS = s_trial, sp = sp_c, n = Eigen::Vector2d::Zero();
    if (yielding) {
      n = s_trial / t;
      sS = c * n;
      sp += (t - c) / ks_ * n;
    }
    sigma = Vec3(sN, sS[0], sS[1]);
    if (!sigma.allFinite() || !sp.allFinite()) return reject();  // k ε overflowed
    trial[0] = kappa;
    trial[1] = omega;
    trial[2] = sp[0];
    trial[3] = sp[1];
    trial[4] = committed[4] + damage_dissipation(kappa) - damage_dissipation(committed[0]) +
               (yielding ? c * (t - c) / ks_ : 0.0);

    if (kind == linkfem::TangentKind::Elastic) {
      tangent = elastic_stiffness();
    } else if (kind == linkfem::TangentKind::Secant) {
      const double kS = yielding ? ks_ * c / t : ks_;
      tangent = Vec3(eN > 0 ? (1 - omega) * kn_ : kn_, kS, kS).asDiagonal();
    } else {  // consistent: dσ/dε of the branch taken
      tangent.setZero();
      tangent(0, 0) = dsN;
      if (yielding) {
        tangent.block<2, 2>(1, 1) = ks_ * c / t * (Eigen::Matrix2d::Identity() - n * n.transpose());
        tangent.block<2, 1>(1, 0) = n * dc;
      } else {
        tangent(1, 1) = tangent(2, 2) = ks_;
      }
    }
    return true;
  }

 private:
  double kn_, ks_, eps0_, epsf_, c0_, mu_;
};

}  // namespace

LINKFEM_PLUGIN() {
  LINKFEM_PLUGIN_MATERIAL(MohrCoulombDamage, "MohrCoulombDamage");
}
