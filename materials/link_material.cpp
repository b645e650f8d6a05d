#include "materials/link_material.hpp"

#include <limits>

namespace linkfem {

void LinkMaterial::init_history(double* h) const {
  const size_t n = history_size();
  for (size_t i = 0; i < n; ++i) h[i] = 0.0;
}

double LinkMaterial::dissipation(const double*) const {
  return history_size() == 0 ? 0.0 : std::numeric_limits<double>::quiet_NaN();
}

bool LinkMaterial::evaluate_extrapolated(const Vec3& eps, const double* committed, const double*, double,
                                         double* trial, const LinkInfo& link, Vec3& sigma, Mat3& tangent) const {
  return evaluate(eps, committed, trial, link, TangentKind::Consistent, sigma, tangent);
}

}  // namespace linkfem
