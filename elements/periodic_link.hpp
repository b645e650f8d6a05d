#pragma once
/// A link that crosses the periodic boundary (docs/model.md §2): it joins particle i
/// with the image j' = j + k∘C of particle j. It wraps a ParticleLink and adds only
/// the transformation T = [I₁₂ | T_E] (9)–(10): K̂ = Tᵀ K T (11), f̂ = Tᵀ f.
/// DOFs: 6 of i, 6 of j, 6 macroscopic strains {Ex, Ey, Ez, Eyz, Ezx, Exy}.
#include <Eigen/Core>

#include "elements/macro_strain.hpp"
#include "elements/particle_link.hpp"

namespace linkfem {

using Mat12x18 = Eigen::Matrix<double, 12, 18>;

class PeriodicLink : public LinkElement {
 public:
  /// shift k (integers), cell sides C, control node index.
  PeriodicLink(ParticleLink link, const Eigen::Vector3i& shift, const Vec3& cell, Index control_node);
  static std::unique_ptr<LinkElement> make(const LinkSpec& s);

  /// The nonzero block of T_E: rows u, v, w of the image × columns E (10).
  const Mat3x6& image_block() const { return te_; }
  /// The full T (12×18) of (9).
  Mat12x18 T() const;
  const Eigen::Vector3i& shift() const { return shift_; }

  // LinkElement
  const ParticleLink& link() const override { return link_; }
  int num_nodes() const override { return 3; }
  std::array<Index, 3> nodes() const override;
  Vec3 strain(const ElemVec& d) const override;
  ElemVec force(const Vec3& sigma) const override;
  ElemMat stiffness(const Mat3& D) const override;

  /// T_E block for a shift and cell: image displacement = T_E · E (7).
  static Mat3x6 image_block(const Eigen::Vector3i& shift, const Vec3& cell);

 private:
  ParticleLink link_;
  Eigen::Vector3i shift_;
  Mat3x6 te_;
  Index control_;
};

}  // namespace linkfem
