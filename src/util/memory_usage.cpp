#include "util/memory_usage.hpp"

#include <sys/resource.h>

namespace linkfem {

PeakMemory peak_memory(MPI_Comm comm) {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const double mine = static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kilobytes
  PeakMemory p;
  MPI_Allreduce(&mine, &p.max_rank_mb, 1, MPI_DOUBLE, MPI_MAX, comm);
  MPI_Allreduce(&mine, &p.sum_mb, 1, MPI_DOUBLE, MPI_SUM, comm);
  MPI_Comm_size(comm, &p.ranks);
  return p;
}

}  // namespace linkfem
