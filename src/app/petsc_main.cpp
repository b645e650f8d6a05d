#include "app/petsc_main.hpp"

#include <petscsys.h>

#include <cstdio>
#include <string>
#include <vector>

#include "app/linkfem_options.hpp"
#include "fem/petsc_handles.hpp"

namespace linkfem {

int run_under_petsc(int argc, char** argv, const char* help, const std::function<int(int rank)>& body,
                    const std::function<void(const InputError&)>& on_input_error) {
  if (PetscInitialize(&argc, &argv, nullptr, help) != 0) return 3;
  // An error inside PETSc comes back as an error code, which LF_PETSC turns
  // into one message (PETSc's own, of where the error arose) instead of a
  // traceback with the whole configure line. PETSc's -on_error_* options keep
  // PETSc's handling for whoever debugs.
  PetscBool debug = PETSC_FALSE, abort = PETSC_FALSE;
  PetscOptionsHasName(nullptr, nullptr, "-on_error_attach_debugger", &debug);
  PetscOptionsHasName(nullptr, nullptr, "-on_error_abort", &abort);
  if (!debug && !abort) PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  int code = 0;
  try {
    check_linkfem_options(std::vector<std::string>(argv + 1, argv + argc));
    code = body(rank);
  } catch (const InputError& e) {
    if (rank == 0) {
      std::fprintf(stderr, "linkfem: error: %s\n", e.what());
      if (on_input_error) on_input_error(e);
    }
    code = 1;
  } catch (const PetscFailure& e) {
    // PETSc's own message of the error where it arose (a factorisation's
    // MUMPS INFOG, a material's exception in a callback), then our call.
    const char* text = nullptr;
    char* specific = nullptr;
    PetscErrorMessage(PETSC_ERR_LIB, &text, &specific);
    std::string why = specific ? specific : "";
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    const std::string line = why.empty() ? e.what() : why + " (" + e.what() + ")";
    std::fprintf(stderr, "linkfem: error (rank %d): %s\n", rank, line.c_str());
    code = 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "linkfem: error (rank %d): %s\n", rank, e.what());
    code = 2;
  }
  PetscFinalize();
  return code;
}

}  // namespace linkfem
