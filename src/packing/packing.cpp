#include "packing/packing.hpp"

#include <cmath>

namespace linkfem {

double Packing::packing_fraction() const {
  double v = 0;
  for (double ri : r) v += 4.0 / 3.0 * M_PI * ri * ri * ri;
  return volume() > 0 ? v / volume() : 0.0;
}

}  // namespace linkfem
