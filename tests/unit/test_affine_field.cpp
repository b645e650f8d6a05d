// The quasi-static predictor's affine field (src/fem/affine_field.hpp): with the
// control node at a macroscopic strain E and the particles moved by
// add_affine_field(E), every link, inside the cell or across its boundary,
// carries the strain tensor ε of E and nothing else: ε_N = n·ε n and the shear
// part |ε n − ε_N n|, computed here from ε and the link's direction alone.
#include <gtest/gtest.h>
#include <petscvec.h>

#include <string>

#include "analysis/sweep_model.hpp"
#include "elements/particle_link.hpp"
#include "fem/affine_field.hpp"
#include "fem/assembler.hpp"
#include "fem/history.hpp"
#include "model/build_model.hpp"
#include "packing/packing_io.hpp"
#include "petsc_test_main.hpp"

using namespace linkfem;

namespace {

const std::string kPacking = std::string(LINKFEM_TEST_DATA) + "/yade_N100_s1.txt";

/// The symmetric strain tensor of E = {Ex, Ey, Ez, Eyz, Ezx, Exy} (engineering shears).
Mat3 strain_tensor(const Vec6& E) {
  Mat3 e;
  e << E[0], E[5] / 2, E[4] / 2, E[5] / 2, E[1], E[3] / 2, E[4] / 2, E[3] / 2, E[2];
  return e;
}

struct Strains {
  double worst_normal = 0, worst_shear = 0, largest = 0;
  long periodic = 0, inside = 0;
};

/// The largest deviation of the link strains from ε's projection, over all links.
Strains link_strains_against_tensor(const Model& m, const Vec6& E, bool affine) {
  HistoryStore history(m);
  Assembler a(m, history);
  PetscVec u = a.create_vector();
  LF_PETSC(VecZeroEntries(u));
  const PetscInt e0 = PetscInt(kDofsPerNode * m.control_node);
  PetscInt lo, hi;
  LF_PETSC(VecGetOwnershipRange(u, &lo, &hi));
  for (int k = 0; k < 6; ++k)
    if (e0 + k >= lo && e0 + k < hi) LF_PETSC(VecSetValue(u, e0 + k, E[k], INSERT_VALUES));
  LF_PETSC(VecAssemblyBegin(u));
  LF_PETSC(VecAssemblyEnd(u));
  if (affine) add_affine_field(m, u, E);

  const Mat3 eps = strain_tensor(E);
  Strains s;
  a.for_each_link(u, [&](const LinkState& ls) {
    const auto& link = ls.link->element->link();
    const Vec3 n = link.frame().row(0).transpose();
    const Vec3 t = eps * n;
    const double normal = n.dot(t);
    const double shear = (t - normal * n).norm();
    s.worst_normal = std::max(s.worst_normal, std::abs(ls.strain[0] - normal));
    s.worst_shear = std::max(s.worst_shear, std::abs(ls.strain.tail<2>().norm() - shear));
    s.largest = std::max(s.largest, ls.strain.norm());
    (ls.link->element->num_nodes() == 3 ? s.periodic : s.inside) += 1;
  });
  return s;
}

}  // namespace

TEST(AffineField, EveryLinkCarriesTheMacroscopicStrain) {
  const Model m = build_model(elastic_model_input(read_packing(kPacking), 1.05, 1.0, 0.25, kPacking),
                              PETSC_COMM_WORLD);
  Vec6 E;
  E << 1e-3, -4e-4, 2.5e-4, 7e-4, -3e-4, 5e-4;
  const Strains s = link_strains_against_tensor(m, E, true);
  ASSERT_GT(s.periodic, 0);
  ASSERT_GT(s.inside, 0);
  EXPECT_LT(s.worst_normal, 1e-15);
  EXPECT_LT(s.worst_shear, 1e-15);
}

TEST(AffineField, WithoutItTheBoundaryLinksTakeTheWholeIncrement) {
  // The state the predictor replaced: E on the control node alone leaves the
  // links inside the cell unstrained and strains the boundary links by about
  // E × (cell side / link length), several times E here and more in larger cells.
  const Model m = build_model(elastic_model_input(read_packing(kPacking), 1.05, 1.0, 0.25, kPacking),
                              PETSC_COMM_WORLD);
  Vec6 E = Vec6::Zero();
  E[0] = 1e-3;
  const Strains s = link_strains_against_tensor(m, E, false);
  EXPECT_GT(s.largest, 2 * E[0]);
}
