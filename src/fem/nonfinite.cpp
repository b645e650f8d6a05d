#include "fem/nonfinite.hpp"

#include <mpi.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

namespace linkfem {

namespace {

MPI_Comm comm_of(PetscObject o) {
  MPI_Comm c;
  LF_PETSC(PetscObjectGetComm(o, &c));
  return c;
}

/// The lowest of the ranks' candidate rows and its value, on every rank. A rank
/// without a candidate passes PETSC_MAX_INT.
NonFiniteEntry agree(MPI_Comm comm, PetscInt mine, double value) {
  PetscInt first = PETSC_MAX_INT;
  MPI_Allreduce(&mine, &first, 1, MPIU_INT, MPI_MIN, comm);
  NonFiniteEntry e;
  if (first == PETSC_MAX_INT) return e;
  // Only the owner of the row contributes; x + 0 keeps NaN and ±inf as they are.
  double v = mine == first ? value : 0.0, all = 0;
  MPI_Allreduce(&v, &all, 1, MPI_DOUBLE, MPI_SUM, comm);
  e.row = first;
  e.value = all;
  return e;
}

std::string vec3_words(const Vec3& v) {
  return "(" + value_word(v[0]) + ", " + value_word(v[1]) + ", " + value_word(v[2]) + ")";
}

}  // namespace

NonFiniteEntry find_nonfinite(Vec v) {
  PetscInt lo = 0, hi = 0;
  LF_PETSC(VecGetOwnershipRange(v, &lo, &hi));
  const PetscScalar* a;
  LF_PETSC(VecGetArrayRead(v, &a));
  PetscInt mine = PETSC_MAX_INT;
  double value = 0;
  for (PetscInt i = lo; i < hi; ++i)
    if (!std::isfinite(a[i - lo])) {
      mine = i;
      value = a[i - lo];
      break;
    }
  LF_PETSC(VecRestoreArrayRead(v, &a));
  return agree(comm_of(PetscObject(v)), mine, value);
}

NonFiniteEntry find_nonfinite(Mat A) {
  PetscInt lo = 0, hi = 0;
  LF_PETSC(MatGetOwnershipRange(A, &lo, &hi));
  PetscInt mine = PETSC_MAX_INT;
  double value = 0;
  for (PetscInt r = lo; r < hi && mine == PETSC_MAX_INT; ++r) {
    PetscInt nc;
    const PetscScalar* vals;
    LF_PETSC(MatGetRow(A, r, &nc, nullptr, &vals));
    for (PetscInt k = 0; k < nc; ++k)
      if (!std::isfinite(vals[k])) {
        mine = r;
        value = vals[k];
        break;
      }
    LF_PETSC(MatRestoreRow(A, r, &nc, nullptr, &vals));
  }
  return agree(comm_of(PetscObject(A)), mine, value);
}

const char* voigt_name(int k) {
  static const char* names[6] = {"xx", "yy", "zz", "yz", "zx", "xy"};
  return k >= 0 && k < 6 ? names[k] : "?";
}

std::string dof_description(const Model& m, PetscInt row, DofMeaning meaning) {
  const Index node = Index(row / kDofsPerNode);
  const int c = int(row % kDofsPerNode);
  if (node == m.control_node)
    return std::string(meaning == DofMeaning::Force ? "macroscopic stress × V, σ_" : "macroscopic strain ε_") +
           voigt_name(c);
  static const char* disp[6] = {"u", "v", "w", "φx", "φy", "φz"};
  static const char* force[6] = {"force f_x", "force f_y", "force f_z", "moment m_x", "moment m_y", "moment m_z"};
  // Only the owner knows the particle behind a node: it tells the others.
  long mine = node >= m.owned_begin() && node < m.owned_particle_end() ? long(m.particle(node)) : -1, particle = -1;
  MPI_Allreduce(&mine, &particle, 1, MPI_LONG, MPI_MAX, m.comm);
  return "particle " + std::to_string(particle) + ", " + (meaning == DofMeaning::Force ? force[c] : disp[c]);
}

std::string value_word(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void NonFiniteLinkFinder::visit(const LinkState& ls) {
  if (ls.stress.allFinite()) return;
  if (first_ && first_->global_id <= ls.link->global_id) return;
  first_ = ls.link;
  strain_ = ls.strain;
  stress_ = ls.stress;
}

std::string NonFiniteLinkFinder::describe() const {
  static_assert(sizeof(Index) == sizeof(std::int64_t));
  std::int64_t mine = first_ ? std::int64_t(first_->global_id) : std::numeric_limits<std::int64_t>::max(),
               first = 0;
  MPI_Allreduce(&mine, &first, 1, MPI_INT64_T, MPI_MIN, model_.comm);
  if (first == std::numeric_limits<std::int64_t>::max()) return "";
  // The rank that holds the link sends its particles, periodicity, strain and
  // stress (the others add zeros, which keep NaN and ±inf as they are).
  double buf[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, all[9];
  if (mine == first) {
    const auto nd = first_->element->nodes();
    buf[0] = double(model_.particle(nd[0]));
    buf[1] = double(model_.particle(nd[1]));
    buf[2] = first_->element->num_nodes() == 3 ? 1.0 : 0.0;
    for (int i = 0; i < 3; ++i) buf[3 + i] = strain_[i], buf[6 + i] = stress_[i];
  }
  MPI_Allreduce(buf, all, 9, MPI_DOUBLE, MPI_SUM, model_.comm);
  return "link " + std::to_string(first) + " (particles " + std::to_string(long(all[0])) + "–" +
         std::to_string(long(all[1])) + (all[2] != 0 ? ", through the cell boundary" : "") +
         "): strain " + vec3_words(Vec3(all[3], all[4], all[5])) + ", stress " +
         vec3_words(Vec3(all[6], all[7], all[8]));
}

std::string nonfinite_link_stress(Assembler& a, Vec u) {
  NonFiniteLinkFinder finder(a.model());
  a.for_each_link(u, [&](const LinkState& ls) { finder.visit(ls); });
  return finder.describe();
}

}  // namespace linkfem
