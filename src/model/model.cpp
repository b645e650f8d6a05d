#include "model/model.hpp"

namespace linkfem {

int Model::rank() const {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

}  // namespace linkfem
