#pragma once
/// The link material interface (docs/model.md §1, §5): link strain ε = u_c / L (4) in
/// the local frame {N, S1, S2} and the link's history in; stress σ and tangent out.
/// A material never sees an element or a node. Materials are const: history
/// lives in arrays owned by the framework (committed / trial, docs/architecture.md, "Seams").
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace linkfem {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// What a material may know about the link it sits on.
struct LinkInfo {
  double length = 0;  ///< L, centre-to-centre
  double area = 0;    ///< facet area A
};

enum class TangentKind { Consistent, Secant, Elastic };

class LinkMaterial {
 public:
  virtual ~LinkMaterial() = default;

  /// Names of the per-link history variables, in storage order (empty: none).
  /// Output, HDF5 and restart handle them by these names.
  virtual std::vector<std::string> history_names() const { return {}; }
  size_t history_size() const { return history_names().size(); }

  /// Initial values of the history variables (default all zero).
  virtual void init_history(double* h) const;

  /// Stress update. `committed` is the history after the last converged step
  /// (read only); `trial` receives the history for this strain. Returns false
  /// if the state is inadmissible (the solver then cuts the step).
  /// Units: ε dimensionless, σ and tangent in the units of k_N.
  virtual bool evaluate(const Vec3& eps, const double* committed, double* trial, const LinkInfo& link,
                        TangentKind kind, Vec3& sigma, Mat3& tangent) const = 0;

  /// IMPL-EX stress update (Oliver, Huespe & Cante 2008; docs/validation.md
  /// "IMPL-EX"): σ and its tangent from the history extrapolated linearly in
  /// the step, h̃ = committed + ratio · (committed − previous), ratio the size of
  /// this step over that of the last; `trial` gets the implicit update of
  /// evaluate() for the same strain, which the next step extrapolates from. σ is
  /// then linear in ε for a fixed h̃ (up to crack closure), so Newton converges
  /// in a few iterations and the tangent stays positive definite past the peak.
  /// The default serves materials without history (σ does not depend on it).
  virtual bool evaluate_extrapolated(const Vec3& eps, const double* committed, const double* previous,
                                     double ratio, double* trial, const LinkInfo& link, Vec3& sigma,
                                     Mat3& tangent) const;
  /// Does evaluate_extrapolated() mean what it says for this material? (default:
  /// only for materials without history).
  virtual bool supports_extrapolation() const { return history_size() == 0; }

  /// What the analyses and writers read from a link's history, never by the
  /// history's names: the scalar damage ω ∈ [0, 1] (0: intact; default 0), the
  /// inelastic strain in the local frame {N, S1, S2} that the recoverable
  /// energy ½ σ·(ε − ε_in) leaves out (default zero), and whether the link
  /// carries no more tension (default ω > kBrokenDamage).
  virtual double damage(const double* history) const { return 0.0; }
  virtual Vec3 inelastic_strain(const double* history) const { return Vec3::Zero(); }
  virtual bool broken(const double* history) const { return damage(history) > kBrokenDamage; }
  static constexpr double kBrokenDamage = 0.99;
  /// Energy the link has dissipated per unit link volume (A·L) since the
  /// virgin state, in the units of k_N: the fracture energy the analyses sum
  /// up. Materials without history dissipate nothing; others that do not
  /// say return NaN ("not known"), never a guess.
  virtual double dissipation(const double* history) const;

  /// Elastic stiffness D = diag(k_N, k_S, k_S) (12)–(13), or its analogue.
  virtual Mat3 elastic_stiffness() const = 0;

  /// Dissipation-free elastic material? (the homogenization requires it)
  virtual bool is_linear() const { return false; }
};

}  // namespace linkfem
