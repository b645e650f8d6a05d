#include "registry/plugin_material.hpp"

namespace linkfem {

template <class F>
auto PluginMaterial::guarded(const char* call, F&& f) const -> decltype(f()) {
  try {
    return f();
  } catch (const std::exception& e) {
    throw PluginFailure(who_ + ": " + call + " failed: " + e.what());
  } catch (...) {
    throw PluginFailure(who_ + ": " + call + " failed: an exception that is not a std::exception");
  }
}

std::vector<std::string> PluginMaterial::history_names() const {
  return guarded("history_names()", [&] { return inner_->history_names(); });
}

void PluginMaterial::init_history(double* h) const {
  guarded("init_history()", [&] { inner_->init_history(h); });
}

bool PluginMaterial::evaluate(const Vec3& eps, const double* committed, double* trial, const LinkInfo& link,
                              TangentKind kind, Vec3& sigma, Mat3& tangent) const {
  return guarded("evaluate()", [&] { return inner_->evaluate(eps, committed, trial, link, kind, sigma, tangent); });
}

bool PluginMaterial::evaluate_extrapolated(const Vec3& eps, const double* committed, const double* previous,
                                           double ratio, double* trial, const LinkInfo& link, Vec3& sigma,
                                           Mat3& tangent) const {
  return guarded("evaluate_extrapolated()", [&] {
    return inner_->evaluate_extrapolated(eps, committed, previous, ratio, trial, link, sigma, tangent);
  });
}

bool PluginMaterial::supports_extrapolation() const {
  return guarded("supports_extrapolation()", [&] { return inner_->supports_extrapolation(); });
}

double PluginMaterial::damage(const double* h) const {
  return guarded("damage()", [&] { return inner_->damage(h); });
}

Vec3 PluginMaterial::inelastic_strain(const double* h) const {
  return guarded("inelastic_strain()", [&] { return Vec3(inner_->inelastic_strain(h)); });
}

bool PluginMaterial::broken(const double* h) const {
  return guarded("broken()", [&] { return inner_->broken(h); });
}

double PluginMaterial::dissipation(const double* h) const {
  return guarded("dissipation()", [&] { return inner_->dissipation(h); });
}

Mat3 PluginMaterial::elastic_stiffness() const {
  return guarded("elastic_stiffness()", [&] { return Mat3(inner_->elastic_stiffness()); });
}

bool PluginMaterial::is_linear() const {
  return guarded("is_linear()", [&] { return inner_->is_linear(); });
}

}  // namespace linkfem
