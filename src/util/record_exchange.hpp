#pragma once
/// Moving plain records between ranks with MPI_Alltoallv: set-up data goes to
/// the rank that will own it (particles to their part, links to the owner of
/// their first end). Rank 0 scattering or gathering is the same call with only
/// one sender or one receiver.
#include <mpi.h>

#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace linkfem {

/// Collective over comm: to_rank[r] is sent to rank r (to_rank may be empty or
/// shorter than the communicator: nothing for the others). Returns what every
/// rank sent here, in the order of the senders' ranks.
template <class Record>
std::vector<Record> exchange_records(const std::vector<std::vector<Record>>& to_rank, MPI_Comm comm) {
  static_assert(std::is_trivially_copyable_v<Record>, "records travel as bytes");
  int size = 1;
  MPI_Comm_size(comm, &size);
  std::vector<int> send_n(size, 0), recv_n(size, 0), send_at(size, 0), recv_at(size, 0);
  size_t total_send = 0;
  for (int r = 0; r < size && r < int(to_rank.size()); ++r) {
    if (to_rank[r].size() > size_t(INT32_MAX)) throw std::length_error("exchange_records: over 2^31 records");
    send_n[r] = int(to_rank[r].size());
    total_send += to_rank[r].size();
  }
  MPI_Alltoall(send_n.data(), 1, MPI_INT, recv_n.data(), 1, MPI_INT, comm);
  std::vector<Record> send;
  send.reserve(total_send);
  for (int r = 0; r < size; ++r) {
    send_at[r] = int(send.size());
    if (r < int(to_rank.size())) send.insert(send.end(), to_rank[r].begin(), to_rank[r].end());
  }
  long total_recv = 0;
  for (int r = 0; r < size; ++r) {
    recv_at[r] = int(total_recv);
    total_recv += recv_n[r];
  }
  if (total_recv > INT32_MAX) throw std::length_error("exchange_records: over 2^31 records to one rank");
  std::vector<Record> recv(static_cast<size_t>(total_recv));
  MPI_Datatype type;
  MPI_Type_contiguous(int(sizeof(Record)), MPI_BYTE, &type);
  MPI_Type_commit(&type);
  MPI_Alltoallv(send.data(), send_n.data(), send_at.data(), type, recv.data(), recv_n.data(), recv_at.data(), type,
                comm);
  MPI_Type_free(&type);
  return recv;
}

}  // namespace linkfem
