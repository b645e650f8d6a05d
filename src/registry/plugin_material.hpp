#pragma once
/// A plug-in's material as LinkFEM holds it: every call goes to the plug-in's
/// own object, and an exception thrown inside one (a std::runtime_error in
/// evaluate() during a Newton iteration, say) comes out as one PluginFailure
/// that names the deck's Material record, the material and the plug-in's
/// library, instead of the plug-in's bare text.
#include <memory>
#include <stdexcept>
#include <string>

#include "materials/link_material.hpp"

namespace linkfem {

/// What a plug-in material threw, with `who` in front: "deck.in:7:1: Material 1
/// (BrittleLink, from plug-in '/…/libbrittle_link.so'): evaluate() failed: …".
class PluginFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Forwards every virtual of LinkMaterial to `inner`; a virtual added to
/// LinkMaterial must be forwarded here too, or plug-ins get its default.
class PluginMaterial final : public LinkMaterial {
 public:
  PluginMaterial(std::unique_ptr<LinkMaterial> inner, std::string who)
      : inner_(std::move(inner)), who_(std::move(who)) {}

  std::vector<std::string> history_names() const override;
  void init_history(double* h) const override;
  bool evaluate(const Vec3& eps, const double* committed, double* trial, const LinkInfo& link, TangentKind kind,
                Vec3& sigma, Mat3& tangent) const override;
  bool evaluate_extrapolated(const Vec3& eps, const double* committed, const double* previous, double ratio,
                             double* trial, const LinkInfo& link, Vec3& sigma, Mat3& tangent) const override;
  bool supports_extrapolation() const override;
  double damage(const double* history) const override;
  Vec3 inelastic_strain(const double* history) const override;
  bool broken(const double* history) const override;
  double dissipation(const double* history) const override;
  Mat3 elastic_stiffness() const override;
  bool is_linear() const override;

 private:
  /// f() of the plug-in; what it throws becomes a PluginFailure naming `call`.
  template <class F>
  auto guarded(const char* call, F&& f) const -> decltype(f());
  std::unique_ptr<LinkMaterial> inner_;
  std::string who_;
};

}  // namespace linkfem
