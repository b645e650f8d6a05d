#pragma once
/// Where a rank's share starts in a global numbering: the sum of the shares of
/// the ranks before it (MPI_Exscan, with rank 0's undefined result made 0).
#include <mpi.h>

#include <vector>

namespace linkfem {

/// Collective: Σ mine over the ranks below this one (0 on rank 0).
long sum_over_lower_ranks(long mine, MPI_Comm comm);

/// Collective, element by element.
std::vector<long> sum_over_lower_ranks(const std::vector<long>& mine, MPI_Comm comm);

}  // namespace linkfem
