#pragma once
/// The element interface seen by the assembler. A link element joins two
/// particle nodes (and, when periodic, the control node of the 6 macroscopic
/// strains); each node has 6 DOFs, so the element has 12 or 18 DOFs.
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "materials/link_material.hpp"

namespace linkfem {

using Index = std::int64_t;
constexpr int kDofsPerNode = 6;
constexpr int kMaxElementDofs = 18;

using ElemVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxElementDofs, 1>;
using ElemMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxElementDofs,
                              kMaxElementDofs>;

class ParticleLink;

class LinkElement {
 public:
  virtual ~LinkElement() = default;
  /// The link mechanics this element is made of (geometry, B, K).
  virtual const ParticleLink& link() const = 0;
  /// Number of 6-DOF nodes: 2 (particles i, j) or 3 (plus the control node).
  virtual int num_nodes() const = 0;
  /// Node indices; entry 2 is the control node when num_nodes() == 3.
  virtual std::array<Index, 3> nodes() const = 0;
  /// Link strain ε (4), local frame, from the element DOF vector (6 per node).
  virtual Vec3 strain(const ElemVec& d) const = 0;
  /// Internal force of the element for link stress σ (local frame).
  virtual ElemVec force(const Vec3& sigma) const = 0;
  /// Element stiffness for the material tangent D (local frame).
  virtual ElemMat stiffness(const Mat3& D) const = 0;
};

}  // namespace linkfem
