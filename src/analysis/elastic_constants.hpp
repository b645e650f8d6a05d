#pragma once
/// Macroscopic elastic constants from D_e (docs/model.md §3): compliance, orthotropic
/// reading (28), isotropy measures (29)–(32), the analytic estimate (26)–(27) and
/// the affine (kinematic) bound (21). Voigt order {xx, yy, zz, yz, zx, xy},
/// engineering shear strains.
#include <Eigen/Core>

#include "materials/link_material.hpp"

namespace linkfem {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

struct Anisotropy {
  double dE = 0, dnu = 0, dG = 0, delta = 0;  ///< (29), (30), (31), (32)
};

struct ElasticConstants {
  Mat6 D = Mat6::Zero();
  Mat6 C = Mat6::Zero();
  Vec3 E = Vec3::Zero();   ///< E1, E2, E3
  Mat3 nu = Mat3::Zero();  ///< ν_ij at (i, j), C_e[i][j] = −ν_ji / E_j (28); diagonal 0
  Vec3 G = Vec3::Zero();   ///< G23, G31, G12
  double E_avg = 0, nu_avg = 0, G_t = 0;  ///< G_t = E_avg / (2(1 + ν_avg))
  Anisotropy anisotropy;
};

/// Read D_e as an orthotropic material (28) and measure its anisotropy (29)–(32).
ElasticConstants elastic_constants(const Mat6& D);

struct AnalyticEstimate {
  double E = 0, nu = 0;
};

/// (26)–(27): ν = (k_N − k_S)/(4k_N + k_S), E = k_N (Σ A_c L_c / (3V)) (2 + 3α)/(4 + α), α = k_S/k_N.
AnalyticEstimate analytic_estimate(double kn, double ks, double sum_area_length_over_volume);

/// The 3×6 map from the macroscopic strain (Voigt, engineering shear) to the
/// link strain in the frame `frame` (rows e_N, e_S1, e_S2): ε_k = e_kᵀ ε n.
Eigen::Matrix<double, 3, 6> affine_strain_map(const Mat3& frame);

/// One link's contribution A L Pᵀ D P to V·D_affine (21).
Mat6 affine_contribution(const Mat3& frame, double area, double length, const Mat3& D);

/// Voigt vector of a symmetric 3×3 tensor {xx, yy, zz, yz, zx, xy}.
Vec6 voigt(const Mat3& s);

}  // namespace linkfem
