#pragma once
/// The frame every PETSc-based subcommand runs in: PetscInitialize, the body,
/// errors turned into exit codes (input error 1, printed once by rank 0; any
/// other error 2, printed by the rank that had it), PetscFinalize.
#include <functional>

#include "util/error.hpp"

namespace linkfem {

/// `body(rank)` returns the exit code. `on_input_error` (optional) runs on
/// rank 0 after the message is printed (e.g. to add a JSON error object).
int run_under_petsc(int argc, char** argv, const char* help, const std::function<int(int rank)>& body,
                    const std::function<void(const InputError&)>& on_input_error = nullptr);

}  // namespace linkfem
