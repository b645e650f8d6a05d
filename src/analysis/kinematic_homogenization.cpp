#include "analysis/kinematic_homogenization.hpp"

#include <mpi.h>

#include <stdexcept>
#include <vector>

#include "analysis/homogenization_checks.hpp"
#include "elements/particle_link.hpp"
#include "fem/assembler.hpp"
#include "fem/linear_solver.hpp"
#include "fem/nonfinite.hpp"

namespace linkfem {

Mat3 periodic_displacement_gradient(const Vec6& E) {
  Mat3 H = Mat3::Zero();
  H(0, 0) = E[0];
  H(1, 1) = E[1];
  H(2, 2) = E[2];
  H(1, 2) = E[3];  // v += Eyz z
  H(2, 0) = E[4];  // w += Ezx x
  H(0, 1) = E[5];  // u += Exy y
  return H;
}

namespace {

/// Rotation vector ω of the skew part W of H: W x = ω × x.
Vec3 skew_rotation(const Mat3& H) {
  const Mat3 W = 0.5 * (H - H.transpose());
  return Vec3(W(2, 1), W(0, 2), W(1, 0));
}

/// Whether particle node n (owned or ghost) lies in the boundary layer.
struct BoundaryLayer {
  const Model& m;
  double layer;
  bool operator[](Index n) const {
    const Vec3& x = m.x(n);
    for (int d = 0; d < 3; ++d)
      if (x[d] <= layer || m.cell[d] - x[d] <= layer) return true;
    return false;
  }
};

}  // namespace

KinematicHomogenizationResult homogenize_kinematic(const Model& model, double layer) {
  KinematicHomogenizationResult res;
  res.layer = layer;
  const BoundaryLayer boundary{model, layer};
  {
    long count[2] = {0, 0};  // boundary, interior
    for (Index n = model.owned_begin(); n < model.owned_particle_end(); ++n) ++count[boundary[n] ? 0 : 1];
    MPI_Allreduce(MPI_IN_PLACE, count, 2, MPI_LONG, MPI_SUM, model.comm);
    res.n_boundary = count[0];
    res.n_interior = count[1];
  }
  const Vec3 centre = 0.5 * model.cell;

  // The reading D_open needs every link through a face to join prescribed particles.
  int bad = 0;
  Mat6 cross = Mat6::Zero(), aff = Mat6::Zero();
  for (const auto& l : model.links) {
    const auto& pl = l.element->link();
    const Mat6 a = affine_contribution(pl.frame(), pl.area(), pl.length(), l.material->elastic_stiffness());
    aff += a;
    if (l.element->num_nodes() != 3) continue;
    cross += a;
    const auto nd = l.element->nodes();
    if (!boundary[nd[0]] || !boundary[nd[1]]) bad = 1;
  }
  MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT, MPI_MAX, model.comm);
  if (bad)
    throw std::invalid_argument("kinematic homogenization: a link through a cell face has an end outside the "
                                "boundary layer of thickness " + std::to_string(layer) +
                                "; the layer must be at least the longest link (2 I_R R)");
  MPI_Allreduce(MPI_IN_PLACE, cross.data(), 36, MPI_DOUBLE, MPI_SUM, model.comm);
  MPI_Allreduce(MPI_IN_PLACE, aff.data(), 36, MPI_DOUBLE, MPI_SUM, model.comm);
  res.D_cross_affine = cross / model.volume;
  res.D_affine = aff / model.volume;

  HistoryStore history(model);
  Assembler asm_(model, history);
  PetscMat K = asm_.create_matrix();
  PetscVec u = asm_.create_vector();
  LF_PETSC(VecZeroEntries(u));
  asm_.assemble(u, nullptr, K, TangentKind::Elastic);
  if (const NonFiniteEntry bad = find_nonfinite(K); bad.found())
    throw std::runtime_error("kinematic homogenization: the stiffness matrix holds " + value_word(bad.value) +
                             " in the row of " + dof_description(model, bad.row, DofMeaning::Force) +
                             " (a link material returned a non-finite tangent)");
  // In the stiffness unit (exact, a power of two): k_N = 1e-300 is solved like
  // k_N = 1. D comes from the link stresses, which do not see the unit.
  LF_PETSC(MatScale(K, 1.0 / stiffness_unit(model, K)));

  // Prescribed: all 6 DOFs of the boundary particles and the 6 macro strains
  // (which only move the images of boundary particles). No pinned particle:
  // the boundary removes the rigid motions.
  PetscInt lo, hi;
  LF_PETSC(MatGetOwnershipRange(K, &lo, &hi));
  Constraints cons;
  for (PetscInt row = lo; row < hi; ++row) {
    const Index n = row / kDofsPerNode;
    if (n == model.control_node || boundary[n]) cons.rows.push_back(row);
  }
  {
    PetscReal norm = 0;
    LF_PETSC(MatNorm(K, NORM_INFINITY, &norm));
    cons.diagonal = norm > 0 ? norm : 1.0;  // keeps the conditioning (as make_constraints)
  }
  PetscMat Kc = constrained_copy(K, cons);
  // Interior clusters with no link to the boundary and interior mechanisms are
  // zero-energy modes: the stabilised preconditioner keeps them out of the
  // factorisation, CG iterates on the exact Kc.
  PetscMat P = stabilised_copy(model, K, Kc, cons, stabilization_from_options());
  PetscKSP ksp = make_linear_solver(model, Kc, P, &res.solver);
  LF_PETSC(KSPSetUp(ksp));

  PetscVec xp = asm_.create_vector(), b = asm_.create_vector(), x = asm_.create_vector();
  for (int k = 0; k < 6; ++k) {
    const Vec6 E = Vec6::Unit(k);
    const Mat3 H = periodic_displacement_gradient(E);
    const Vec3 w = skew_rotation(H);
    {
      PetscScalar* a;
      LF_PETSC(VecGetArray(xp, &a));
      for (PetscInt row = lo; row < hi; ++row) a[row - lo] = 0;
      for (PetscInt row = lo; row < hi; ++row) {
        const Index n = row / kDofsPerNode;
        const int c = int(row % kDofsPerNode);
        if (n == model.control_node) a[row - lo] = E[c];
        else if (boundary[n]) a[row - lo] = c < 3 ? (H * (model.x(n) - centre))[c] : w[c - 3];
      }
      LF_PETSC(VecRestoreArray(xp, &a));
    }
    prescribed_rhs(K, xp, cons, b);
    const std::string load_case = "load case " + std::to_string(k + 1) + " (ε_" + voigt_name(k) + " = 1)";
    res.iterations[k] = solve_or_throw(model, ksp, b, x, "kinematic homogenization: the linear solve of " + load_case);
    // Love–Weber σ = (1/V) Σ F ⊗ l, all links and the inside ones; and the
    // boundary reactions of the inside links, Σ_boundary f ⊗ (x − x_c), equal
    // to the latter when the interior is in equilibrium.
    Mat3 s[3] = {Mat3::Zero(), Mat3::Zero(), Mat3::Zero()};  // all, inside, reactions
    NonFiniteLinkFinder bad_link(model);
    asm_.for_each_link(x, [&](const LinkState& ls) {
      bad_link.visit(ls);
      const auto& pl = ls.link->element->link();
      const Vec3 F = pl.facet_force(ls.stress);  // on j; i gets −F
      const Mat3 fl = F * (2.0 * pl.half_branch()).transpose();
      s[0] += fl;
      if (ls.link->element->num_nodes() == 3) return;
      s[1] += fl;
      const auto nd = ls.link->element->nodes();
      if (boundary[nd[1]]) s[2] += F * (model.x(nd[1]) - centre).transpose();
      if (boundary[nd[0]]) s[2] -= F * (model.x(nd[0]) - centre).transpose();
    });
    if (const std::string bad = bad_link.describe(); !bad.empty())
      throw std::runtime_error("kinematic homogenization: " + load_case + ": the link stress is not finite at " + bad);
    for (auto& t : s) MPI_Allreduce(MPI_IN_PLACE, t.data(), 9, MPI_DOUBLE, MPI_SUM, model.comm);
    res.D.col(k) = voigt(0.5 * (s[0] + s[0].transpose()) / model.volume);
    res.D_open.col(k) = voigt(0.5 * (s[1] + s[1].transpose()) / model.volume);
    res.D_open_reactions.col(k) = voigt(0.5 * (s[2] + s[2].transpose()) / model.volume);
  }
  res.constants = elastic_constants(0.5 * (res.D + res.D.transpose()));
  res.constants_open = elastic_constants(0.5 * (res.D_open + res.D_open.transpose()));
  check_finite("kinematic homogenization", "D_e (kinematic)", res.D, res.constants);
  check_finite("kinematic homogenization", "D_e (kinematic, cut)", res.D_open, res.constants_open);
  return res;
}

}  // namespace linkfem
