#pragma once
/// The study's inelastic link (docs/model.md §5): isotropic damage in the normal
/// direction (33) with the continuous exponential softening law (corrected (34)),
/// and perfectly plastic shear (35)–(37) with cohesion c₀(1 − ω), optionally with
/// Mohr–Coulomb friction (c₀(1 − ω) − σ_N tan φ) and non-associated flow.
#include "deck/params.hpp"
#include "materials/link_material.hpp"

namespace linkfem {

class LinkDamagePlastic : public LinkMaterial {
 public:
  /// The material constants, for building the material without a deck.
  struct Params {
    double kn = 0;      ///< normal stiffness k_N (stress per unit strain), > 0
    double ks = 0;      ///< shear stiffness k_S (stress per unit strain), ≥ 0
    double eps0 = 0;    ///< elastic limit strain ε_0 (peak stress k_N ε_0), > 0
    double epsf = 0;    ///< softening strain scale ε_f, > 0
    double c0 = 0;      ///< shear cohesion c₀ of the undamaged link (stress units), ≥ 0
    double tanphi = 0;  ///< friction coefficient tan φ, ≥ 0 (0: the study's case)
  };

  /// History slots, in storage order (history_names()).
  enum Slot { kKappa = 0, kOmega = 1, kEpsSp1 = 2, kEpsSp2 = 3, kDissipated = 4, kSlots = 5 };

  explicit LinkDamagePlastic(const ParamValues& p);
  /// Throws std::invalid_argument for constants outside the ranges above.
  explicit LinkDamagePlastic(const Params& p);
  static ParamSpec params();

  /// "kappa" (largest tensile ε_N reached, 0 initially), "omega" (damage of
  /// that κ), "eps_sp1", "eps_sp2" (plastic shear strain, local frame),
  /// "dissipated" (energy dissipated per link volume: damage_dissipation(κ)
  /// plus the slip work Σ c |Δε_Sp|).
  std::vector<std::string> history_names() const override;

  /// σ = (σ_N, σ_S1, σ_S2) for the local strain ε, from the committed history
  /// only (so repeated calls in a Newton loop give the same answer); trial gets
  /// κ, ω, ε_Sp of this strain. Returns false for a non-finite strain (trial is
  /// then a copy of committed, σ = 0, tangent = D; likewise if k ε overflows).
  bool evaluate(const Vec3& eps, const double* committed, double* trial, const LinkInfo& link,
                TangentKind kind, Vec3& sigma, Mat3& tangent) const override;
  Mat3 elastic_stiffness() const override;

  double damage(const double* h) const override { return h[kOmega]; }
  double dissipation(const double* h) const override { return h[kDissipated]; }
  /// Energy per link volume dissipated by damage up to κ: ∫ ½ k_N κ² dω over
  /// (34), = ½ k_N ε_0² + k_N ε_0 ε_f (1 − e^{−x}) − ½ k_N ε_0 κ e^{−x} with
  /// x = (κ − ε_0)/ε_f (the area under the softening curve less the energy
  /// still stored at κ); 0 for κ ≤ ε_0, k_N ε_0 (ε_0/2 + ε_f) for κ → ∞.
  double damage_dissipation(double kappa) const;
  Vec3 inelastic_strain(const double* h) const override { return Vec3(0.0, h[kEpsSp1], h[kEpsSp2]); }

  /// IMPL-EX: the damage of the extrapolated κ̃ on the secant (1 − ω(κ̃) H(ε_N)) k_N
  /// and shear k_S (ε_S − ε̃_Sp) about the extrapolated plastic strain; trial as
  /// evaluate(). The tangent diag((1 − ω̃ H) k_N, k_S, k_S) is exact for that σ.
  bool evaluate_extrapolated(const Vec3& eps, const double* committed, const double* previous, double ratio,
                             double* trial, const LinkInfo& link, Vec3& sigma, Mat3& tangent) const override;
  bool supports_extrapolation() const override { return true; }

  /// Damage ω(κ) of the corrected law (34): 0 for κ ≤ ε_0, else
  /// 1 − (ε_0/κ) exp(−(κ − ε_0)/ε_f).
  double omega_of(double kappa) const;

  const Params& constants() const { return p_; }

 private:
  /// The inadmissible answer: trial = committed, σ = 0, tangent = D, false.
  bool reject(const double* committed, double* trial, Vec3& sigma, Mat3& tangent) const;
  Params p_;
};

}  // namespace linkfem
