#include "model/link_geometry_warnings.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "util/warnings.hpp"

namespace linkfem {

void warn_unequal_radii(double rmin, double rmax, MPI_Comm comm, bool power) {
  if (!(rmin > 0) || !(rmax / rmin - 1 > kUnequalRadii)) return;
  char buf[512];
  if (power)
    std::snprintf(buf, sizeof buf,
                  "the radii range from %.6g to %.6g (ratio %.4g): with geometry power each link's facet is its face of "
                  "the power diagram (its area and centroid), but the analytic estimate (26)-(27) and the "
                  "stabilisation use the first particle's radius",
                  rmin, rmax, rmax / rmin);
  else
    std::snprintf(buf, sizeof buf,
                "the radii range from %.6g to %.6g (ratio %.4g): the model (docs/model.md §1) takes spheres of one "
                "radius R; links are formed at L <= I_R (R_i + R_j) with area pi min(R_i, R_j)^2 unless given, and "
                "the analytic estimate (26)-(27) and the stabilisation use the first particle's radius",
                rmin, rmax, rmax / rmin);
  warn(comm, buf);
}

void LinkGeometryWatch::visit(double ri, double rj, double length, std::int64_t particle_i, std::int64_t particle_j) {
  const double r = std::min(ri, rj);
  const double overlap = (ri + rj - length) / r;
  const double close = r / length;  // large when the centres nearly coincide
  if (overlap > kDeepOverlap) ++n_deep_;
  if (close > 1 / kNearlyCoincident) ++n_close_;
  if (overlap > overlap_.value) overlap_ = {overlap, particle_i, particle_j, ri, rj, length};
  if (close > close_.value) close_ = {close, particle_i, particle_j, ri, rj, length};
}

namespace {
/// The rank holding the largest `value` sends its pair to all.
void agree_on_worst(double& value, std::int64_t* ids, double* geom, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  struct {
    double v;
    int rank;
  } mine{value, rank}, top{};
  MPI_Allreduce(&mine, &top, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm);
  value = top.v;
  MPI_Bcast(ids, 2, MPI_INT64_T, top.rank, comm);
  MPI_Bcast(geom, 3, MPI_DOUBLE, top.rank, comm);
}
}  // namespace

void LinkGeometryWatch::warn_collectively(MPI_Comm comm) const {
  long counts[2] = {n_deep_, n_close_};
  MPI_Allreduce(MPI_IN_PLACE, counts, 2, MPI_LONG, MPI_SUM, comm);
  if (counts[0] == 0 && counts[1] == 0) return;
  const bool close = counts[1] > 0;
  Worst w = close ? close_ : overlap_;
  std::int64_t ids[2] = {w.i, w.j};
  double geom[3] = {w.ri, w.rj, w.length};
  agree_on_worst(w.value, ids, geom, comm);
  char buf[640];
  if (close)
    std::snprintf(buf, sizeof buf,
                  "particles %lld and %lld (input indices) are only %.3g R apart (radii %.6g and %.6g): nearly "
                  "coincident, a duplicated particle? (%ld link(s) shorter than %.0e R); such a link is %.3g times "
                  "stiffer than one between touching spheres",
                  static_cast<long long>(ids[0]), static_cast<long long>(ids[1]),
                  geom[2] / std::min(geom[0], geom[1]), geom[0], geom[1], counts[1], kNearlyCoincident,
                  (geom[0] + geom[1]) / geom[2]);
  else
    std::snprintf(buf, sizeof buf,
                  "particles %lld and %lld (input indices) overlap by %.3g R (centres %.6g apart, radii %.6g and "
                  "%.6g); %ld link(s) overlap by more than %.2g R: the model (docs/model.md §1) links touching or "
                  "nearly touching spheres, a jammed packing overlaps by ~1e-3 R",
                  static_cast<long long>(ids[0]), static_cast<long long>(ids[1]), w.value, geom[2], geom[0], geom[1],
                  counts[0], kDeepOverlap);
  warn(comm, buf);
}

}  // namespace linkfem
