#pragma once
// Scratch paths of the unit tests: under the test's temporary folder (its own
// TMPDIR under ctest, tests/isolated.sh) and, for a test run by hand, marked
// with the process id (rank 0's, so all ranks of an MPI test agree), so that
// two runs at once never write the same file.
#include <mpi.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace linkfem::test {

inline std::filesystem::path temp_path(const std::string& name) {
  long pid = ::getpid();
  int mpi = 0;
  MPI_Initialized(&mpi);
  if (mpi) MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  return std::filesystem::temp_directory_path() / (name + "." + std::to_string(pid));
}

}  // namespace linkfem::test
