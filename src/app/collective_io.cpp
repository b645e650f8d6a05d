#include "app/collective_io.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace linkfem {

std::string read_file_collective(const std::string& path, const SourceLoc& where, size_t max_bytes,
                                 MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::string text, error;
  if (rank == 0) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
      error = "'" + path + "' is a folder, expected a file";
    } else {
      std::ifstream f(path, std::ios::binary);
      if (!f) {
        error = "cannot open '" + path + "': " + std::strerror(errno);
      } else {
        const auto size = std::filesystem::file_size(path, ec);
        if (!ec && size > max_bytes) {
          // In bytes: MiB rounded down read "0 MiB, over the limit of 0 MiB" for small limits.
          error = "'" + path + "' is " + std::to_string(size) + " bytes, over the input limit of " +
                  std::to_string(max_bytes) + " bytes (raise it with --max-input-mb N)";
        } else {
          std::ostringstream ss;
          ss << f.rdbuf();
          text = ss.str();
        }
      }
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
