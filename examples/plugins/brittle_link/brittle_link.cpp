// BrittleLink: a link that softens exponentially once stretched past eps0, in
// tension and shear alike; in compression its crack closes (sigma_N undamaged).
//   equivalent strain  e = sqrt(<eps_N>^2 + (k_S/k_N) |eps_S|^2)
//   history            kappa = the largest e reached so far
//   damage             omega = 1 - (eps0/kappa) exp(-(kappa - eps0)/epsf)  (kappa > eps0;
//                      the corrected (34) of docs/model.md §5)
//   stress             sigma_N = k_N eps_N (1 - omega if eps_N > 0),  sigma_S = (1 - omega) k_S eps_S
// The damage feeds on the energy 1/2 k_N e^2 the link would store undamaged, so
// what it dissipates depends on kappa alone (dissipation() below).
#include <algorithm>
#include <cmath>

#include "registry/plugin_api.hpp"

namespace {

using linkfem::Mat3;
using linkfem::Vec3;

class BrittleLink : public linkfem::LinkMaterial {
 public:
  // The deck record: declared once, validated by LinkFEM before the constructor runs.
  static linkfem::ParamSpec params() {
    linkfem::ParamSpec s;
    s.real("kn", "normal stiffness k_N").required().positive();
    s.real("ks", "shear stiffness k_S").required().positive();
    s.real("eps0", "equivalent strain at the peak stress k_N eps0").required().positive();
    s.real("epsf", "strain scale of the exponential softening").required().positive();
    return s;
  }
  explicit BrittleLink(const linkfem::ParamValues& p)
      : kn_(p.real("kn")), ks_(p.real("ks")), eps0_(p.real("eps0")), epsf_(p.real("epsf")) {}

  // One history variable per link; LinkFEM stores, commits, rolls back and writes it.
  std::vector<std::string> history_names() const override { return {"kappa_eq"}; }

  Mat3 elastic_stiffness() const override { return Vec3(kn_, ks_, ks_).asDiagonal(); }

  bool evaluate(const Vec3& eps, const double* committed, double* trial, const linkfem::LinkInfo&,
                linkfem::TangentKind kind, Vec3& sigma, Mat3& tangent) const override {
    if (!eps.allFinite()) return false;  // LinkFEM cuts the step
    const double eN = std::max(eps[0], 0.0);  // only tension damages the normal direction
    const double e = std::sqrt(eN * eN + ks_ / kn_ * (eps[1] * eps[1] + eps[2] * eps[2]));
    const bool loading = e > committed[0] && e > eps0_;
    const double kappa = std::max(e, committed[0]);
    trial[0] = kappa;
    const double omega = omega_of(kappa);

    // s: the stress of the damaged parts, undamaged; sigma = (1 - omega) s + compression.
    const Vec3 s(kn_ * eN, ks_ * eps[1], ks_ * eps[2]);
    sigma = (1 - omega) * s;
    sigma[0] += kn_ * std::min(eps[0], 0.0);

    const Vec3 d(eps[0] > 0 ? kn_ : 0.0, ks_, ks_);  // d s / d eps
    tangent = ((1 - omega) * d).asDiagonal();
    if (eps[0] <= 0) tangent(0, 0) = kn_;
    if (kind == linkfem::TangentKind::Elastic) tangent = elastic_stiffness();
    if (kind == linkfem::TangentKind::Consistent && loading) {
      // d omega/d eps = omega'(kappa) s / (k_N kappa), so the correction is symmetric.
      const double domega = (1 - omega) * (1 / kappa + 1 / epsf_);
      tangent -= domega / (kn_ * kappa) * s * s.transpose();
    }
    return true;
  }

  // What LinkFEM's analyses read of the history: damage (counts of damaged and
  // broken links, dissipation control, the "separated" end) and dissipation.
  double damage(const double* h) const override { return omega_of(h[0]); }
  // Energy per link volume: the integral of 1/2 k_N kappa^2 d omega from eps0 to kappa.
  double dissipation(const double* h) const override {
    if (h[0] <= eps0_) return 0.0;
    const double decay = std::exp(-(h[0] - eps0_) / epsf_);
    return kn_ * eps0_ * (0.5 * eps0_ + epsf_ * (1 - decay) - 0.5 * h[0] * decay);
  }

 private:
  double omega_of(double kappa) const {
    return kappa <= eps0_ ? 0.0 : 1 - eps0_ / kappa * std::exp(-(kappa - eps0_) / epsf_);
  }
  double kn_, ks_, eps0_, epsf_;
};

}  // namespace

LINKFEM_PLUGIN() { LINKFEM_PLUGIN_MATERIAL(BrittleLink, "BrittleLink"); }
