#include "fem/affine_field.hpp"

#include "fem/petsc_handles.hpp"

namespace linkfem {

void add_affine_field(const Model& m, Vec x, const Vec6& dE) {
  PetscInt lo = 0, hi = 0;
  LF_PETSC(VecGetOwnershipRange(x, &lo, &hi));
  const Vec3 origin = m.pinned_x;
  const Vec3 spin = macro_spin(dE);
  PetscScalar* a;
  LF_PETSC(VecGetArray(x, &a));
  for (Index n = lo / kDofsPerNode; n < hi / kDofsPerNode && n < m.n_particle_nodes; ++n) {
    PetscScalar* b = a + (kDofsPerNode * n - lo);
    const Vec3 u = macro_displacement_block(m.x(n) - origin) * dE;
    for (int c = 0; c < 3; ++c) {
      b[c] += u[c];
      b[3 + c] += spin[c];
    }
  }
  LF_PETSC(VecRestoreArray(x, &a));
}

}  // namespace linkfem
