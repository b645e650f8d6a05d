#pragma once
/// Warnings: a result that is computed but deserves doubt (a heavily
/// overlapping packing, a peak on the first step, a packing relaxed only to
/// its iteration limit). Printed at once as "linkfem: warning: ..." on stderr
/// and counted, so that a summary can say how many there were. Errors that make
/// a result wrong are exceptions, never warnings (docs/robustness.md).
#include <mpi.h>

#include <string>
#include <vector>

namespace linkfem {

/// Prints the warning (by the caller: call it on one rank, or use the
/// collective form) and keeps it.
void warn(const std::string& message);

/// Collective form: every rank calls it with the same message; rank 0 prints.
void warn(MPI_Comm comm, const std::string& message);

/// The warnings of this process so far, in order.
const std::vector<std::string>& warnings_so_far();

}  // namespace linkfem
