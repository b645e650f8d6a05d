#include "materials/link_material.hpp"

namespace linkfem {

void LinkMaterial::init_history(double* h) const {
  const size_t n = history_size();
  for (size_t i = 0; i < n; ++i) h[i] = 0.0;
}

}  // namespace linkfem
