#include "analysis/hardware_bound.hpp"

#include <mpi.h>

#include <algorithm>

#include "fem/petsc_handles.hpp"
#include "util/triad.hpp"

namespace linkfem {

std::map<std::string, double> measure_hardware_bound(const Model& m, Mat P, const std::map<std::string, double>& timings,
                                                     double iterations, double assembled_nonzeros) {
  std::map<std::string, double> h;
  // Three arrays of 8·10⁶ doubles (192 MB) per rank: far beyond any cache, all
  // ranks at once, as in the run, so the sum is what the ranks share.
  MPI_Barrier(m.comm);
  double triad = triad_bandwidth(8000000, 1, 5);
  MPI_Allreduce(MPI_IN_PLACE, &triad, 1, MPI_DOUBLE, MPI_SUM, m.comm);
  h["triad_GBps"] = triad;

  // One SpMV of P (the stored matrix the CG operator applies): the best of 10.
  PetscVec x, y;
  LF_PETSC(MatCreateVecs(P, x.out(), y.out()));
  LF_PETSC(VecSet(x, 1.0));
  LF_PETSC(MatMult(P, x, y));  // warm-up: the scatter's buffers
  double best = 1e300;
  for (int rep = 0; rep < 10; ++rep) {
    MPI_Barrier(m.comm);
    const double t0 = MPI_Wtime();
    LF_PETSC(MatMult(P, x, y));
    double dt = MPI_Wtime() - t0;
    MPI_Allreduce(MPI_IN_PLACE, &dt, 1, MPI_DOUBLE, MPI_MAX, m.comm);
    best = std::min(best, dt);
  }
  MatInfo info;
  LF_PETSC(MatGetInfo(P, MAT_GLOBAL_SUM, &info));
  PetscInt rows, cols;
  LF_PETSC(MatGetSize(P, &rows, &cols));
  // AIJ: a value and a column index per entry, a row pointer per row; x read, y written.
  const double entry = sizeof(PetscScalar) + sizeof(PetscInt);
  const double bytes = info.nz_used * entry + double(rows) * (sizeof(PetscInt) + 2 * sizeof(PetscScalar));
  h["spmv_matrix_nonzeros"] = info.nz_used;
  h["spmv_s"] = best;
  h["spmv_bytes"] = bytes;
  h["spmv_GBps"] = bytes / best / 1e9;
  h["spmv_fraction_of_bound"] = h["spmv_GBps"] / triad;
  auto phase = [&](const char* name) {
    const auto it = timings.find(name);
    return it == timings.end() ? 0.0 : it->second;
  };
  h["solve_in_spmv"] = phase("solve") / best;
  h["spmv_per_iteration"] = iterations > 0 ? phase("solve") / best / iterations : 0.0;
  h["solver_setup_in_spmv"] = phase("solver_setup") / best;
  // The assembly writes every entry of K (value and index) at least once.
  h["assembly_bytes"] = assembled_nonzeros * entry;
  h["assembly_GBps"] = phase("assembly") > 0 ? h["assembly_bytes"] / phase("assembly") / 1e9 : 0.0;
  h["assembly_fraction_of_bound"] = h["assembly_GBps"] / triad;
  return h;
}

}  // namespace linkfem
