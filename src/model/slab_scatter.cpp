#include "model/slab_scatter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "util/record_exchange.hpp"

namespace linkfem {

namespace {

struct ParticleRecord {
  std::int64_t id;
  double x[3];
  double r;
  int own;
};

/// Distance from coordinate v to the interval [lo, hi) on a circle of length c.
double periodic_gap(double v, double lo, double hi, double c) {
  double best = c;
  for (double s : {-c, 0.0, c}) {
    const double w = v + s;
    best = std::min(best, w < lo ? lo - w : (w >= hi ? w - hi : 0.0));
  }
  return best;
}

}  // namespace

int slab_of(double x, double cx, int size) { return std::clamp(int(x / (cx / size)), 0, size - 1); }

SlabParticles scatter_by_slab(const Packing& on_root, double halo, bool all_on_root, MPI_Comm comm) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  SlabParticles out;
  double head[4] = {double(on_root.size()), on_root.cell.x(), on_root.cell.y(), on_root.cell.z()};
  MPI_Bcast(head, 4, MPI_DOUBLE, 0, comm);
  out.n_total = Index(head[0]);
  out.cell = Vec3(head[1], head[2], head[3]);

  std::vector<std::vector<ParticleRecord>> to_rank;
  if (rank == 0) {
    to_rank.resize(size);
    const double width = out.cell.x() / size;
    // Slabs whose halo can reach a particle: those within `reach` slabs of its
    // own, or every other slab when that window wraps round the cell.
    const int reach = int(std::ceil(halo / width)) + 1;
    const bool every_slab = 2 * reach + 1 >= size;
    const int k_lo = every_slab ? 1 : -reach, k_hi = every_slab ? size - 1 : reach;
    for (Index a = 0; a < out.n_total; ++a) {
      const Vec3& x = on_root.x[a];
      ParticleRecord rec{a, {x.x(), x.y(), x.z()}, on_root.r[a], 1};
      const int slab = all_on_root ? 0 : slab_of(x.x(), out.cell.x(), size);
      to_rank[slab].push_back(rec);
      if (all_on_root || size == 1) continue;
      rec.own = 0;
      for (int k = k_lo; k <= k_hi; ++k) {
        const int t = ((slab + k) % size + size) % size;
        if (k != 0 && periodic_gap(x.x(), t * width, (t + 1) * width, out.cell.x()) <= halo)
          to_rank[t].push_back(rec);
      }
    }
  }
  const std::vector<ParticleRecord> mine = exchange_records(to_rank, comm);
  out.local.cell = out.cell;
  out.id.reserve(mine.size());
  for (const auto& p : mine) {  // from rank 0 only: already ascending
    out.id.push_back(p.id);
    out.own.push_back(char(p.own));
    out.local.x.emplace_back(p.x[0], p.x[1], p.x[2]);
    out.local.r.push_back(p.r);
  }
  return out;
}

}  // namespace linkfem
