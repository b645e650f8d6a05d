#include "elements/periodic_link.hpp"

namespace linkfem {

Mat3x6 PeriodicLink::image_block(const Eigen::Vector3i& shift, const Vec3& cell) {
  return macro_displacement_block(shift.cast<double>().cwiseProduct(cell));  // s = k∘C (7)
}

PeriodicLink::PeriodicLink(ParticleLink link, const Eigen::Vector3i& shift, const Vec3& cell,
                           Index control_node)
    : link_(std::move(link)), shift_(shift), te_(image_block(shift, cell)), control_(control_node) {}

std::array<Index, 3> PeriodicLink::nodes() const {
  const auto n = link_.nodes();
  return {n[0], n[1], control_};
}

Mat12x18 PeriodicLink::T() const {
  Mat12x18 t = Mat12x18::Zero();
  t.leftCols<12>().setIdentity();
  t.block<3, 6>(6, 12) = te_;
  return t;
}

Vec3 PeriodicLink::strain(const ElemVec& d) const {
  Vec12 d12 = d.head<12>();
  d12.segment<3>(6) += te_ * d.segment<6>(12);  // image translation (7)
  return link_.strain12(d12);
}

ElemVec PeriodicLink::force(const Vec3& sigma) const {
  const Vec12 f = link_.force12(sigma);
  ElemVec out(18);
  out.head<12>() = f;
  out.tail<6>() = te_.transpose() * f.segment<3>(6);  // Tᵀ f
  return out;
}

ElemMat PeriodicLink::stiffness(const Mat3& D) const {
  // Tᵀ K T (11) = (A/L) (B T)ᵀ D (B T); B T = [B | B_j' T_E], B_j' the
  // translation columns of the image particle.
  const Mat3x12 b = link_.B();
  Eigen::Matrix<double, 3, 18> bt;
  bt.leftCols<12>() = b;
  bt.rightCols<6>() = b.middleCols<3>(6) * te_;
  const Eigen::Matrix<double, 18, 3> btd = bt.transpose() * D;
  return (link_.area() / link_.length()) * btd * bt;
}

std::unique_ptr<LinkElement> PeriodicLink::make(const LinkSpec& s) {
  return std::make_unique<PeriodicLink>(s.facet ? ParticleLink(s.i, s.j, s.branch, s.area, *s.facet)
                                                : ParticleLink(s.i, s.j, s.branch, s.area),
                                        s.shift, s.cell,
                                        s.control_node);
}

LINKFEM_REGISTER_ELEMENT(PeriodicLink, "PeriodicLink");

}  // namespace linkfem
