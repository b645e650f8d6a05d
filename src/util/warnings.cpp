#include "util/warnings.hpp"

#include <cstdio>

namespace linkfem {

namespace {
std::vector<std::string>& store() {
  static std::vector<std::string> w;
  return w;
}
}  // namespace

void warn(const std::string& message) {
  store().push_back(message);
  std::fprintf(stderr, "linkfem: warning: %s\n", message.c_str());
  std::fflush(stderr);
}

void warn(MPI_Comm comm, const std::string& message) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) {
    warn(message);
  } else {
    store().push_back(message);
  }
}

const std::vector<std::string>& warnings_so_far() { return store(); }

}  // namespace linkfem
