#include "app/collective_io.hpp"

#include <algorithm>

#include "util/bounded_read.hpp"

namespace linkfem {

std::string read_file_collective(const std::string& path, const SourceLoc& where, size_t max_bytes,
                                 MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::string text, error;
  if (rank == 0) {
    try {
      text = read_bounded(path, max_bytes, SourceLoc{});
    } catch (const InputError& e) {
      error = e.message();
    }
  }
  for (std::string* s : {&error, &text}) {
    unsigned long long n = s->size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
    s->resize(n);
    // Broadcast in chunks below INT_MAX.
    for (unsigned long long off = 0; off < n; off += (1ull << 30)) {
      const int len = int(std::min<unsigned long long>(1ull << 30, n - off));
      MPI_Bcast(s->data() + off, len, MPI_CHAR, 0, comm);
    }
  }
  if (!error.empty()) throw InputError(where, error);
  return text;
}

}  // namespace linkfem
