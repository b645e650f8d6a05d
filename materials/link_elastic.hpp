#pragma once
/// Linear elastic link: σ = D ε, D = diag(k_N, k_S, k_S) (docs/model.md (12)–(13)).
#include "deck/params.hpp"
#include "materials/link_material.hpp"

namespace linkfem {

class LinkElastic : public LinkMaterial {
 public:
  explicit LinkElastic(const ParamValues& p);
  LinkElastic(double kn, double ks) : kn_(kn), ks_(ks) {}
  static ParamSpec params();

  bool evaluate(const Vec3& eps, const double* committed, double* trial, const LinkInfo& link,
                TangentKind kind, Vec3& sigma, Mat3& tangent) const override;
  Mat3 elastic_stiffness() const override;
  bool is_linear() const override { return true; }

 private:
  double kn_, ks_;
};

}  // namespace linkfem
