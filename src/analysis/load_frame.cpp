#include "analysis/load_frame.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace linkfem {

namespace {

/// Voigt (engineering shear) → symmetric tensor.
Mat3 strain_tensor(const Vec6& e) {
  Mat3 t;
  t << e[0], 0.5 * e[5], 0.5 * e[4],  //
      0.5 * e[5], e[1], 0.5 * e[3],   //
      0.5 * e[4], 0.5 * e[3], e[2];
  return t;
}

/// Symmetric tensor → Voigt with engineering shear.
Vec6 strain_voigt(const Mat3& t) {
  Vec6 e;
  e << t(0, 0), t(1, 1), t(2, 2), t(1, 2) + t(2, 1), t(0, 2) + t(2, 0), t(0, 1) + t(1, 0);
  return e;
}

}  // namespace

Mat6 voigt_strain_rotation(const Mat3& Q) {
  // ε = Qᵀ ε' Q (Q's rows are the frame axes): map each unit frame component.
  Mat6 R;
  for (int k = 0; k < 6; ++k) R.col(k) = strain_voigt(Q.transpose() * strain_tensor(Vec6::Unit(k)) * Q);
  return R;
}

Mat3 frame_from_axis(const Vec3& d) {
  if (!(d.norm() > 0) || !d.allFinite()) throw std::invalid_argument("the load direction must be a non-zero vector");
  const Vec3 e1 = d.normalized();
  // The global axis least aligned with e1 gives a well-conditioned e2.
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(e1[i]) < std::abs(e1[k])) k = i;
  const Vec3 e2 = (Vec3::Unit(k) - e1[k] * e1).normalized();
  Mat3 Q;
  Q.row(0) = e1;
  Q.row(1) = e2;
  Q.row(2) = e1.cross(e2);
  return Q;
}

Mat3 frame_from_shear(const Vec3& n, const Vec3& d) {
  if (!(n.norm() > 0) || !n.allFinite()) throw std::invalid_argument("the shear plane normal must be a non-zero vector");
  const Vec3 e2 = n.normalized();
  const Vec3 t = d - d.dot(e2) * e2;
  if (!(t.norm() > 1e-6 * d.norm())) throw std::invalid_argument("the shear direction must not be parallel to the plane normal");
  const Vec3 e1 = t.normalized();
  Mat3 Q;
  Q.row(0) = e1;
  Q.row(1) = e2;
  Q.row(2) = e1.cross(e2);
  return Q;
}

Vec3 direction_from_angles(double phi_deg, double theta_deg) {
  const double f = std::numbers::pi / 180.0;
  const double p = phi_deg * f, t = theta_deg * f;
  return Vec3(std::cos(t) * std::cos(p), std::cos(t) * std::sin(p), std::sin(t));
}

}  // namespace linkfem
