#pragma once
/// Macroscopic load frames for mixed control (docs/model.md §6): a rotated frame
/// Q (rows = the frame's unit axes e1', e2', e3', global components) and the
/// Voigt strain map E = R ε' from frame strains to global strains. Voigt order
/// {xx, yy, zz, yz, zx, xy}, engineering shear, in both frames. Since the work
/// S·E equals S'·ε' for every ε', the frame stress is S' = Rᵀ S.
#include <Eigen/Core>

#include "analysis/elastic_constants.hpp"
#include "materials/link_material.hpp"

namespace linkfem {

/// R(Q): E = R ε' for a frame with axes the rows of the rotation Q.
Mat6 voigt_strain_rotation(const Mat3& Q);

/// A right-handed orthonormal frame whose first axis is d (normalised). The
/// other two axes are arbitrary but deterministic (uniaxial stress does not
/// depend on them).
Mat3 frame_from_axis(const Vec3& d);

/// The frame (e1' = d, e2' = n, e3' = d × n) of a shear in the plane with
/// normal n along direction d; d is made orthogonal to n first. Throws
/// std::invalid_argument if d is (nearly) parallel to n or either is zero.
Mat3 frame_from_shear(const Vec3& n, const Vec3& d);

/// Unit vector at azimuth phi (from x towards y) and elevation theta (from the
/// xy-plane towards z), both in degrees.
Vec3 direction_from_angles(double phi_deg, double theta_deg);

/// What a load segment controls, in its frame: driven = the Voigt index of the
/// driven frame strain component (0 = ε'_11 for uniaxial, 5 = γ'_12 for shear),
/// or -1 when all six global components are prescribed (R = I).
struct LoadFrame {
  Mat3 Q = Mat3::Identity();
  Mat6 R = Mat6::Identity();
  int driven = -1;
};

}  // namespace linkfem
