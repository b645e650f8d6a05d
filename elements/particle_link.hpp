#pragma once
/// The pseudo-truss between two rigid particles (docs/model.md §1): contact facet at
/// the midpoint, area A, local frame {e_N, e_S1, e_S2}, B from (5)–(6) in the
/// rigid-motion-consistent form, K = (A/L) Bᵀ D B (14).
#include <Eigen/Core>

#include <memory>

#include "elements/link_element.hpp"
#include "registry/element_registry.hpp"

namespace linkfem {

using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12, Eigen::RowMajor>;
using Mat3x12 = Eigen::Matrix<double, 3, 12>;

class ParticleLink : public LinkElement {
 public:
  /// i, j: node indices; branch = x_j' − x_i (centre i to the centre of j or of
  /// its periodic image); area A of the facet.
  ParticleLink(Index i, Index j, const Vec3& branch, double area);
  /// The same with the facet at x_i + facet (a tessellation's face centroid,
  /// `Links ... geometry power`): lever arms facet − 0 from x_i and
  /// facet − branch from x_j' (docs/derivations.md, "Power diagram").
  ParticleLink(Index i, Index j, const Vec3& branch, double area, const Vec3& facet);
  static std::unique_ptr<LinkElement> make(const LinkSpec& s);

  /// Rows e_N, e_S1, e_S2 (global components). e_S1 is built from e_N alone, so
  /// swapping i and j gives the opposite e_N and a consistent frame.
  const Mat3& frame() const { return frame_; }
  double length() const { return length_; }
  double area() const { return area_; }
  /// Δ = half the branch vector (the lever arm of both particles, docs/model.md §1).
  const Vec3& half_branch() const { return half_; }
  /// The facet point relative to x_i (the midpoint Δ unless given).
  const Vec3& facet_point() const { return lever_i_; }
  LinkInfo info() const { return {length_, area_}; }

  /// Displacement jump at the facet, global frame: u_j − u_i − (φ_i + φ_j) × Δ
  /// (facet at c: u_j + φ_j × (c − x_j') − u_i − φ_i × (c − x_i)).
  Vec3 jump(const Vec12& d) const;
  /// B = eᵀ B_l (5)–(6), 3×12.
  Mat3x12 B() const;
  /// ε = B d / L (4).
  Vec3 strain12(const Vec12& d) const { return frame_ * jump(d) / length_; }
  /// f = A Bᵀ σ (14).
  Vec12 force12(const Vec3& sigma) const;
  /// K = (A/L) Bᵀ D B (14).
  Mat12 stiffness12(const Mat3& D) const;
  /// Force on particle j (global frame) for stress σ; particle i gets the opposite.
  Vec3 facet_force(const Vec3& sigma) const { return area_ * frame_.transpose() * sigma; }

  // LinkElement
  const ParticleLink& link() const override { return *this; }
  int num_nodes() const override { return 2; }
  std::array<Index, 3> nodes() const override { return {i_, j_, -1}; }
  Vec3 strain(const ElemVec& d) const override { return strain12(d.head<12>()); }
  ElemVec force(const Vec3& sigma) const override { return force12(sigma); }
  ElemMat stiffness(const Mat3& D) const override { return stiffness12(D); }

 private:
  Index i_, j_;
  Mat3 frame_;
  Vec3 half_;
  Vec3 lever_i_, lever_j_;  ///< facet point − x_i, facet point − x_j'
  bool midpoint_ = true;    ///< the facet at the midpoint: the form of docs/model.md §1
  double length_, area_;
};

}  // namespace linkfem
