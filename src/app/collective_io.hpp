#pragma once
/// Input files under MPI: rank 0 reads, everybody gets the same bytes (or the
/// same error), so no rank ever needs its own copy of a deck (docs/architecture.md, "Parallel layout").
#include <mpi.h>

#include <string>

#include "util/error.hpp"

namespace linkfem {

/// Read a whole file on rank 0 and broadcast it. Throws InputError (on every
/// rank) naming the file and `where` it was referenced if it cannot be read or
/// exceeds max_bytes.
std::string read_file_collective(const std::string& path, const SourceLoc& where, size_t max_bytes, MPI_Comm comm);

}  // namespace linkfem
