#pragma once
/// RAII ownership of PETSc objects, and a check macro for code outside PETSc
/// callbacks: a failing PETSc call becomes a C++ exception (PETSc has already
/// printed its traceback). Inside callbacks use PetscCall and never throw.
#include <petscksp.h>
#include <petscsnes.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace linkfem {

class PetscFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

#define LF_PETSC(call)                                                                      \
  do {                                                                                      \
    PetscErrorCode lf_ierr_ = (call);                                                       \
    if (lf_ierr_) throw ::linkfem::PetscFailure(std::string("PETSc error ") +             \
                                                std::to_string(int(lf_ierr_)) + " in " #call \
                                                " (" __FILE__ ":" + std::to_string(__LINE__) + ")"); \
  } while (0)

template <class T, PetscErrorCode (*Destroy)(T*)>
class PetscHandle {
 public:
  PetscHandle() = default;
  explicit PetscHandle(T h) : h_(h) {}
  PetscHandle(const PetscHandle&) = delete;
  PetscHandle& operator=(const PetscHandle&) = delete;
  PetscHandle(PetscHandle&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  PetscHandle& operator=(PetscHandle&& o) noexcept {
    if (this != &o) { reset(); h_ = std::exchange(o.h_, nullptr); }
    return *this;
  }
  ~PetscHandle() { reset(); }
  void reset() {
    if (h_) Destroy(&h_);
    h_ = nullptr;
  }
  operator T() const { return h_; }
  T get() const { return h_; }
  T* out() { reset(); return &h_; }  ///< for PETSc "create" calls
  explicit operator bool() const { return h_ != nullptr; }

 private:
  T h_ = nullptr;
};

using PetscMat = PetscHandle<Mat, MatDestroy>;
using PetscVec = PetscHandle<Vec, VecDestroy>;
using PetscKSP = PetscHandle<KSP, KSPDestroy>;
using PetscSNES = PetscHandle<SNES, SNESDestroy>;
using PetscIS = PetscHandle<IS, ISDestroy>;
using PetscNullSpace = PetscHandle<MatNullSpace, MatNullSpaceDestroy>;
using PetscScatter = PetscHandle<VecScatter, VecScatterDestroy>;

}  // namespace linkfem
