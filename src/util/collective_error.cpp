#include "util/collective_error.hpp"

#include <climits>
#include <string>

#include "util/error.hpp"

namespace linkfem {

namespace {

void broadcast_string(std::string& s, int root, MPI_Comm comm) {
  unsigned long n = s.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG, root, comm);
  s.resize(n);
  if (n) MPI_Bcast(s.data(), int(n), MPI_CHAR, root, comm);
}

}  // namespace

void agree_on_input_errors(MPI_Comm comm, const std::function<void()>& step) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  SourceLoc loc;
  std::string message;
  int failed = INT_MAX;
  try {
    step();
  } catch (const InputError& e) {
    failed = rank;
    loc = e.loc();
    message = e.message();
  }
  int first = INT_MAX;
  MPI_Allreduce(&failed, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == INT_MAX) return;
  broadcast_string(loc.file, first, comm);
  broadcast_string(message, first, comm);
  int lc[2] = {loc.line, loc.col};
  MPI_Bcast(lc, 2, MPI_INT, first, comm);
  loc.line = lc[0];
  loc.col = lc[1];
  throw InputError(loc, message);
}

}  // namespace linkfem
