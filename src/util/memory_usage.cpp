#include "util/memory_usage.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <fstream>
#include <string>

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

double available_memory_bytes() {
  std::ifstream f("/proc/meminfo");
  std::string key;
  double kb = 0;
  while (f >> key >> kb) {
    if (key == "MemAvailable:") return kb * 1024.0;
    f.ignore(256, '\n');
  }
  return double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGESIZE));
}

}  // namespace linkfem
