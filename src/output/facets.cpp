#include "output/facets.hpp"

#include <cmath>
#include <numbers>

#include "elements/particle_link.hpp"
#include "elements/periodic_link.hpp"

namespace linkfem {

std::array<Vec3, kFacetVertices> facet_polygon(const ModelLink& link, const Model& model) {
  const ParticleLink& pl = link.element->link();
  const Vec3 centre = model.x(link.element->nodes()[0]) + pl.facet_point();
  const Vec3 s1 = pl.frame().row(1).transpose(), s2 = pl.frame().row(2).transpose();
  // A regular n-gon of circumradius r has area (n/2) r² sin(2π/n).
  constexpr double n = kFacetVertices, step = 2 * std::numbers::pi / n;
  const double r = std::sqrt(2 * pl.area() / (n * std::sin(step)));
  std::array<Vec3, kFacetVertices> v;
  for (int k = 0; k < kFacetVertices; ++k) v[k] = centre + r * (std::cos(k * step) * s1 + std::sin(k * step) * s2);
  return v;
}

Eigen::Vector3i link_shift(const ModelLink& link) {
  if (const auto* p = dynamic_cast<const PeriodicLink*>(link.element.get())) return p->shift();
  return Eigen::Vector3i::Zero();
}

}  // namespace linkfem
