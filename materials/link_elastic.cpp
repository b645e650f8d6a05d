#include "materials/link_elastic.hpp"

#include "registry/material_registry.hpp"

namespace linkfem {

ParamSpec LinkElastic::params() {
  ParamSpec s;
  s.real("kn", "normal stiffness k_N (stress per unit strain)").required().positive();
  s.real("ks", "shear stiffness k_S (stress per unit strain)").required().min(0.0);
  return s;
}

LinkElastic::LinkElastic(const ParamValues& p) : kn_(p.real("kn")), ks_(p.real("ks")) {}

Mat3 LinkElastic::elastic_stiffness() const { return Vec3(kn_, ks_, ks_).asDiagonal(); }

bool LinkElastic::evaluate(const Vec3& eps, const double*, double*, const LinkInfo&, TangentKind,
                           Vec3& sigma, Mat3& tangent) const {
  tangent = elastic_stiffness();
  sigma = tangent * eps;
  return true;
}

LINKFEM_REGISTER_MATERIAL(LinkElastic, "LinkElastic");

}  // namespace linkfem
