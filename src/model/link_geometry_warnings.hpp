#pragma once
/// Warnings about a packing the model of docs/model.md §1 was not made for:
/// spheres of one radius R, linked when touching or nearly touching. The run
/// goes on (the numbers are those of the model applied to this input), but the
/// user is told, on stderr, once per run.
#include <mpi.h>

#include <cstdint>

namespace linkfem {

/// Overlap δ = R_i + R_j − L beyond this fraction of min(R_i, R_j) is warned about.
constexpr double kDeepOverlap = 0.1;
/// Centres closer than this fraction of min(R_i, R_j): nearly coincident.
constexpr double kNearlyCoincident = 1e-3;
/// Radii differing by more than this fraction: not the model's one radius.
constexpr double kUnequalRadii = 1e-6;

/// Collective: warns when rmax / rmin − 1 > kUnequalRadii.
void warn_unequal_radii(double rmin, double rmax, MPI_Comm comm, bool power = false);

/// Collects, over this rank's links, the deepest overlap and the closest
/// centres; warn_collectively() then names the worst pair of all ranks.
class LinkGeometryWatch {
 public:
  void visit(double ri, double rj, double length, std::int64_t particle_i, std::int64_t particle_j);
  void warn_collectively(MPI_Comm comm) const;

 private:
  struct Worst {
    double value = -1;  ///< overlap / min R, or min R / L for closeness
    std::int64_t i = -1, j = -1;
    double ri = 0, rj = 0, length = 0;
  };
  Worst overlap_, close_;
  long n_deep_ = 0, n_close_ = 0;
};

}  // namespace linkfem
