#pragma once
/// Peak resident memory of the ranks of a run, for the reports and the
/// scaling benchmarks (so per-rank memory is measured by the program itself,
/// not guessed from the launcher).
#include <mpi.h>

namespace linkfem {

struct PeakMemory {
  double max_rank_mb = 0;  ///< largest peak resident set of one rank, MiB
  double sum_mb = 0;       ///< sum of the ranks' peaks, MiB
  int ranks = 1;
};

/// The ranks' peak resident set sizes so far (getrusage), reduced over comm.
/// Collective.
PeakMemory peak_memory(MPI_Comm comm);

/// Memory this machine can give a new allocation now, in bytes: MemAvailable
/// of /proc/meminfo, or the physical memory where that is not readable.
double available_memory_bytes();

}  // namespace linkfem
