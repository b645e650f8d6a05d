#include "materials/link_material.hpp"

namespace linkfem {

void LinkMaterial::init_history(double* h) const {
  const size_t n = history_size();
  for (size_t i = 0; i < n; ++i) h[i] = 0.0;
}

bool LinkMaterial::evaluate_extrapolated(const Vec3& eps, const double* committed, const double*, double,
                                         double* trial, const LinkInfo& link, Vec3& sigma, Mat3& tangent) const {
  return evaluate(eps, committed, trial, link, TangentKind::Consistent, sigma, tangent);
}

}  // namespace linkfem
