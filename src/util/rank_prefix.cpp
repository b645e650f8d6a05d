#include "util/rank_prefix.hpp"

namespace linkfem {

long sum_over_lower_ranks(long mine, MPI_Comm comm) {
  return sum_over_lower_ranks(std::vector<long>{mine}, comm)[0];
}

std::vector<long> sum_over_lower_ranks(const std::vector<long>& mine, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::vector<long> before(mine.size(), 0);
  MPI_Exscan(mine.data(), before.data(), int(mine.size()), MPI_LONG, MPI_SUM, comm);
  if (rank == 0) before.assign(mine.size(), 0);  // MPI_Exscan leaves rank 0's result undefined
  return before;
}

}  // namespace linkfem
