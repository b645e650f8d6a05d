#pragma once
/// Input errors under MPI when only some ranks can see them (e.g. only rank 0
/// holds the packing): every rank must leave together, or the others wait
/// forever in the next collective call.
#include <mpi.h>

#include <functional>

namespace linkfem {

/// Collective over comm: runs `step` on every rank. If it throws InputError on
/// any rank, every rank throws the InputError of the lowest such rank (same
/// place, same message).
void agree_on_input_errors(MPI_Comm comm, const std::function<void()>& step);

}  // namespace linkfem
