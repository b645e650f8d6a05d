#include "elements/particle_link.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace linkfem {

/// A unit vector normal to n. Any choice is valid (isotropic shear, docs/model.md §1);
/// this one is a smooth function of n away from the pole, deterministic.
static Vec3 normal_to(const Vec3& n) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return (a - a.dot(n) * n).normalized();
}

ParticleLink::ParticleLink(Index i, Index j, const Vec3& branch, double area, const Vec3& facet)
    : ParticleLink(i, j, branch, area) {
  lever_i_ = facet;
  lever_j_ = facet - branch;
  midpoint_ = false;
}

ParticleLink::ParticleLink(Index i, Index j, const Vec3& branch, double area)
    : i_(i), j_(j), half_(0.5 * branch), lever_i_(half_), lever_j_(-half_), length_(branch.norm()), area_(area) {
  if (!(length_ > 0)) throw std::invalid_argument("ParticleLink: zero-length link");
  const Vec3 en = branch / length_;
  const Vec3 es1 = normal_to(en);
  frame_.row(0) = en;
  frame_.row(1) = es1;
  frame_.row(2) = en.cross(es1);
}

Vec3 ParticleLink::jump(const Vec12& d) const {
  const Vec3 ui = d.segment<3>(0), phi_i = d.segment<3>(3);
  const Vec3 uj = d.segment<3>(6), phi_j = d.segment<3>(9);
  if (!midpoint_) return uj + phi_j.cross(lever_j_) - ui - phi_i.cross(lever_i_);
  return uj - ui - (phi_i + phi_j).cross(half_);
}

Mat3x12 ParticleLink::B() const {
  // B_l of docs/model.md §1 (the consistent form): [[u]] = B_l d.
  // (φ × Δ) = −[Δ]× φ, so −(φ × Δ) = [Δ]× φ with [Δ]× the cross-product matrix.
  auto skew = [](const Vec3& a) {
    Mat3 m;
    m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
    return m;
  };
  Eigen::Matrix<double, 3, 12> bl;
  // Facet at c: −φ_i × Δ_i = [Δ_i]× φ_i and φ_j × Δ_j = −[Δ_j]× φ_j.
  if (midpoint_)
    bl << -Mat3::Identity(), skew(half_), Mat3::Identity(), skew(half_);
  else
    bl << -Mat3::Identity(), skew(lever_i_), Mat3::Identity(), -skew(lever_j_);
  return frame_ * bl;
}

Vec12 ParticleLink::force12(const Vec3& sigma) const { return area_ * B().transpose() * sigma; }

Mat12 ParticleLink::stiffness12(const Mat3& D) const {
  const Mat3x12 b = B();
  return (area_ / length_) * b.transpose() * D * b;
}

std::unique_ptr<LinkElement> ParticleLink::make(const LinkSpec& s) {
  if (s.facet) return std::make_unique<ParticleLink>(s.i, s.j, s.branch, s.area, *s.facet);
  return std::make_unique<ParticleLink>(s.i, s.j, s.branch, s.area);
}

LINKFEM_REGISTER_ELEMENT(ParticleLink, "ParticleLink");

}  // namespace linkfem
