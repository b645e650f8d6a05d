#include "app/petsc_main.hpp"

#include <petscsys.h>

#include <cstdio>

namespace linkfem {

int run_under_petsc(int argc, char** argv, const char* help, const std::function<int(int rank)>& body,
                    const std::function<void(const InputError&)>& on_input_error) {
  if (PetscInitialize(&argc, &argv, nullptr, help) != 0) return 3;
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  int code = 0;
  try {
    code = body(rank);
  } catch (const InputError& e) {
    if (rank == 0) {
      std::fprintf(stderr, "linkfem: error: %s\n", e.what());
      if (on_input_error) on_input_error(e);
    }
    code = 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "linkfem: error (rank %d): %s\n", rank, e.what());
    code = 2;
  }
  PetscFinalize();
  return code;
}

}  // namespace linkfem
