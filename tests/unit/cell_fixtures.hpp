#pragma once
// Test fixtures shared by the homogenization tests: model input for a packing
// with LinkElastic links, the simple cubic cell and its closed form.
#include <cmath>
#include <memory>
#include <string>

#include "analysis/elastic_constants.hpp"
#include "materials/link_elastic.hpp"
#include "model/model_input.hpp"

namespace linkfem::test {

inline ModelInput make_input(const Packing& p, double ratio, double kn, double ks,
                             const std::string& analysis = "homogenization") {
  ModelInput in;
  in.analysis = analysis;
  in.packing = p;
  in.packing_source = "test";
  LinksRule rule;
  rule.ratio = ratio;
  rule.material = 1;
  in.links_rule = rule;
  in.materials[1] = {1, "LinkElastic", std::make_shared<LinkElastic>(kn, ks), {}};
  return in;
}

/// n×n×n simple cubic cell of spheres of radius R at (i + ½) a, a = 2R.
inline Packing simple_cubic(int n, double R) {
  Packing p;
  const double a = 2 * R;
  p.cell = Vec3::Constant(n * a);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        p.x.emplace_back((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a);
        p.r.push_back(R);
      }
  return p;
}

/// docs/derivations.md: D_e = diag(π k_N/4 ×3, π k_S/8 ×3) for R = 1 (any R:
/// A/a² = π/4 is scale free).
inline Mat6 simple_cubic_closed_form(double kn, double ks) {
  Mat6 D = Mat6::Zero();
  for (int i = 0; i < 3; ++i) {
    D(i, i) = M_PI * kn / 4;
    D(3 + i, 3 + i) = M_PI * ks / 8;
  }
  return D;
}

inline double rel(const Mat6& a, const Mat6& b) { return (a - b).norm() / b.norm(); }

}  // namespace linkfem::test
