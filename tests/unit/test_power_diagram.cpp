// The periodic power diagram against identities that hold for any
// tessellation of the periodic cell (docs/derivations.md, "Power diagram:
// closure and the uniform strain"): the cells fill the cell, each cell is
// closed (Σ A n = 0), Σ_faces A (c − x_i) ⊗ n = V_i I per cell, so
// Σ A L n ⊗ n = V I over all faces; and the closed forms of the simple cubic
// and FCC lattices.
#include <gtest/gtest.h>

#include <cmath>

#include "model/power_diagram.hpp"
#include "packing/generator.hpp"

using namespace linkfem;

namespace {

Packing lattice(const std::vector<Eigen::Vector3d>& basis, int n, double a, double r) {
  Packing p;
  p.cell = Eigen::Vector3d::Constant(n * a);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const auto& b : basis) {
          p.x.push_back((Eigen::Vector3d(i, j, k) + b) * a);
          p.r.push_back(r);
        }
  return p;
}

/// Per cell: Σ A n and Σ A (c − x_i) ⊗ n (the face seen from j has the
/// opposite normal and the lever c − x_j' = c_i − branch).
void check_closure(const Packing& p, const PowerDiagram& d, double tol) {
  const size_t n = p.size();
  std::vector<Eigen::Vector3d> an(n, Eigen::Vector3d::Zero());
  std::vector<Eigen::Matrix3d> acn(n, Eigen::Matrix3d::Zero());
  Eigen::Matrix3d alnn = Eigen::Matrix3d::Zero();
  double area_scale = 0;
  for (const auto& f : d.faces) {
    const double len = f.branch.norm();
    const Eigen::Vector3d nrm = f.branch / len;
    an[f.i] += f.area * nrm;
    an[f.j] -= f.area * nrm;
    acn[f.i] += f.area * f.centroid * nrm.transpose();
    acn[f.j] -= f.area * (f.centroid - f.branch) * nrm.transpose();
    alnn += f.area * len * nrm * nrm.transpose();
    area_scale = std::max(area_scale, f.area);
  }
  double vsum = 0;
  for (size_t i = 0; i < n; ++i) {
    vsum += d.volume[i];
    EXPECT_LT(an[i].norm(), tol * area_scale) << "cell " << i << " is not closed";
    EXPECT_LT((acn[i] - d.volume[i] * Eigen::Matrix3d::Identity()).norm(), tol * d.volume[i]) << "cell " << i;
  }
  EXPECT_NEAR(vsum, p.volume(), tol * p.volume());
  EXPECT_LT((alnn - p.volume() * Eigen::Matrix3d::Identity()).norm(), tol * p.volume());
}

}  // namespace

TEST(PowerDiagram, SimpleCubicCellsAreCubes) {
  const double a = 2.0;
  const Packing p = lattice({Eigen::Vector3d(0.5, 0.5, 0.5)}, 4, a, 1.0);
  const PowerDiagram d = power_diagram(p);
  ASSERT_EQ(d.faces.size(), 3 * p.size());  // 6 faces per cell, each shared
  for (const auto& f : d.faces) {
    EXPECT_NEAR(f.area, a * a, 1e-12);
    EXPECT_NEAR(f.branch.norm(), a, 1e-12);
    EXPECT_LT((f.centroid - 0.5 * f.branch).norm(), 1e-12);  // the face's centre is the midpoint
  }
  for (double v : d.volume) EXPECT_NEAR(v, a * a * a, 1e-12);
  check_closure(p, d, 1e-12);
}

TEST(PowerDiagram, FccCellsAreRhombicDodecahedra) {
  // Cube side a, 4 particles per cube: 12 neighbours at a/√2, each face at
  // a/(2√2) from the centre; V_cell = a³/4 = 12 · (1/3) A a/(2√2) gives A = √2 a²/8.
  const double a = 2 * std::sqrt(2.0);
  const Packing p = lattice({{0.25, 0.25, 0.25}, {0.75, 0.75, 0.25}, {0.75, 0.25, 0.75}, {0.25, 0.75, 0.75}}, 3, a, 1.0);
  const PowerDiagram d = power_diagram(p);
  ASSERT_EQ(d.faces.size(), 6 * p.size());
  for (const auto& f : d.faces) {
    EXPECT_NEAR(f.area, std::sqrt(2.0) * a * a / 8, 1e-12);
    EXPECT_NEAR(f.branch.norm(), a / std::sqrt(2.0), 1e-12);
    EXPECT_LT((f.centroid - 0.5 * f.branch).norm(), 1e-12);
  }
  for (double v : d.volume) EXPECT_NEAR(v, a * a * a / 4, 1e-12);
  check_closure(p, d, 1e-12);
}

TEST(PowerDiagram, RadicalPlaneOfUnequalNeighbours) {
  // Two simple cubic sublattices (CsCl-like) with radii 1 and 0.6: the face
  // between unequal neighbours lies on the radical plane, at
  // h = (L² + r_i² − r_j²) / (2L) from x_i.
  const double a = 2.4;
  Packing p = lattice({{0.25, 0.25, 0.25}, {0.75, 0.75, 0.75}}, 3, a, 1.0);
  for (size_t i = 1; i < p.size(); i += 2) p.r[i] = 0.6;
  const PowerDiagram d = power_diagram(p);
  int unequal = 0;
  for (const auto& f : d.faces) {
    const double len = f.branch.norm();
    const double h = (len * len + p.r[f.i] * p.r[f.i] - p.r[f.j] * p.r[f.j]) / (2 * len);
    EXPECT_NEAR(f.centroid.dot(f.branch / len), h, 1e-12);
    unequal += p.r[f.i] != p.r[f.j];
  }
  EXPECT_GT(unequal, 0);
  check_closure(p, d, 1e-12);
}

TEST(PowerDiagram, JammedPackingsCloseAndFillTheCell) {
  for (const char* radii : {"equal", "fuller 1 4", "uniform 0.5 1"}) {
    GeneratorOptions o;
    o.n = 150;
    o.seed = 3;
    o.radii = parse_radii_spec(radii, "test");
    const Packing p = generate_packing(o);
    const PowerDiagram d = power_diagram(p);
    SCOPED_TRACE(radii);
    check_closure(p, d, 1e-11);
    // Every face is normal to its line of centres and lies on the radical plane.
    for (const auto& f : d.faces) {
      const double len = f.branch.norm();
      const double h = (len * len + p.r[f.i] * p.r[f.i] - p.r[f.j] * p.r[f.j]) / (2 * len);
      ASSERT_NEAR(f.centroid.dot(f.branch / len), h, 1e-9 * len);
    }
  }
}
