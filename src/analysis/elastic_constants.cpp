#include "analysis/elastic_constants.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace linkfem {

ElasticConstants elastic_constants(const Mat6& D) {
  ElasticConstants ec;
  ec.D = D;
  ec.C = D.inverse();
  for (int i = 0; i < 3; ++i) ec.E[i] = 1.0 / ec.C(i, i);
  for (int i = 0; i < 3; ++i) ec.G[i] = 1.0 / ec.C(3 + i, 3 + i);
  // (28): C[i][j] = −ν_ji / E_j, so ν_ij = −C[j][i] E_i.
  double nu_sum = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) {
        ec.nu(i, j) = -ec.C(j, i) * ec.E[i];
        nu_sum += ec.nu(i, j);
      }
  ec.E_avg = ec.E.mean();
  ec.nu_avg = nu_sum / 6.0;
  ec.G_t = ec.E_avg / (2.0 * (1.0 + ec.nu_avg));
  auto& a = ec.anisotropy;
  for (int i = 0; i < 3; ++i) a.dE = std::max(a.dE, std::abs(ec.E[i] - ec.E_avg) / ec.E_avg);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) a.dnu = std::max(a.dnu, std::abs(ec.nu(i, j) - ec.nu_avg) / std::abs(ec.nu_avg));
  for (int i = 0; i < 3; ++i) a.dG = std::max(a.dG, std::abs(ec.G[i] - ec.G_t) / ec.G_t);
  double dmax = 0;  // entries that vanish for an isotropic material
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      const bool coupling = (i < 3) != (j < 3);
      const bool shear_offdiag = i >= 3 && j >= 3 && i != j;
      if (coupling || shear_offdiag) dmax = std::max(dmax, std::abs(D(i, j)));
    }
  a.delta = dmax / ec.E_avg;
  return ec;
}

AnalyticEstimate analytic_estimate(double kn, double ks, double sal_over_v) {
  const double alpha = ks / kn;
  return {kn * sal_over_v / 3.0 * (2.0 + 3.0 * alpha) / (4.0 + alpha), (kn - ks) / (4.0 * kn + ks)};
}

Eigen::Matrix<double, 3, 6> affine_strain_map(const Mat3& frame) {
  const Vec3 n = frame.row(0).transpose();
  Eigen::Matrix<double, 3, 6> P;
  for (int k = 0; k < 3; ++k) {
    const Vec3 e = frame.row(k).transpose();
    P(k, 0) = e.x() * n.x();
    P(k, 1) = e.y() * n.y();
    P(k, 2) = e.z() * n.z();
    P(k, 3) = 0.5 * (e.y() * n.z() + e.z() * n.y());
    P(k, 4) = 0.5 * (e.z() * n.x() + e.x() * n.z());
    P(k, 5) = 0.5 * (e.x() * n.y() + e.y() * n.x());
  }
  return P;
}

Mat6 affine_contribution(const Mat3& frame, double area, double length, const Mat3& D) {
  const auto P = affine_strain_map(frame);
  return area * length * P.transpose() * D * P;
}

Vec6 voigt(const Mat3& s) {
  Vec6 v;
  v << s(0, 0), s(1, 1), s(2, 2), s(1, 2), s(2, 0), s(0, 1);
  return v;
}

}  // namespace linkfem
