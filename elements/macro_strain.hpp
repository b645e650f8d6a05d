#pragma once
/// The kinematics of the six macroscopic strains E = {Ex, Ey, Ez, Eyz, Ezx, Exy}
/// (docs/model.md (7), (10)): a point at offset s from another moves by T_E(s) · E
/// relative to it, u' = u + Ex sx + Exy sy, v' = v + Ey sy + Eyz sz,
/// w' = w + Ez sz + Ezx sx. The periodic link applies it to the image shift; the
/// affine field of the quasi-static predictor applies it to every position.
#include <Eigen/Core>

#include "materials/link_material.hpp"

namespace linkfem {

using Mat3x6 = Eigen::Matrix<double, 3, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

/// T_E(s): rows u, v, w × columns Ex Ey Ez Eyz Ezx Exy (10).
inline Mat3x6 macro_displacement_block(const Vec3& s) {
  Mat3x6 te = Mat3x6::Zero();
  te(0, 0) = s.x();
  te(0, 5) = s.y();
  te(1, 1) = s.y();
  te(1, 3) = s.z();
  te(2, 2) = s.z();
  te(2, 4) = s.x();
  return te;
}

/// The spin of the field x ↦ T_E(x) · E, i.e. half its curl, −½ (Eyz, Ezx, Exy):
/// particles that turn with it leave every link with the symmetric part of the
/// displacement gradient alone (the jump of docs/model.md §1 is then ε · branch).
inline Vec3 macro_spin(const Vec6& E) { return -0.5 * Vec3(E[3], E[4], E[5]); }

}  // namespace linkfem
