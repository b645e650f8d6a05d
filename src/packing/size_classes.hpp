#pragma once
/// φ and coordination per size class of a polydisperse packing: which
/// particles fill the volume and which carry the contact network (in
/// polydisperse jamming the small ones are most often the rattlers).
#include <cstdint>
#include <vector>

#include "packing/contacts.hpp"
#include "packing/size_distribution.hpp"

namespace linkfem {

struct SizeClass {
  double r_lo = 0, r_hi = 0;     ///< radii in [r_lo, r_hi) (the last class includes r_hi)
  std::int64_t count = 0;
  double phi = 0;                ///< Σ_class (4/3)π r³ / V: the classes' φ add up to the packing's
  double z = 0;                  ///< mean contacts of the class's particles (rattlers included)
  std::int64_t rattlers = 0;
  double z_nonrattler = 0;       ///< mean contacts with non-rattlers of the class's non-rattlers
};

/// Class edges in radius: one class for equal radii, the sieve intervals for
/// a sieve table, else four classes of equal width in ln r between the
/// packing's smallest and largest radius.
std::vector<double> size_class_edges(const SizeDistribution& d, const std::vector<double>& r);

/// The classes of `p` between `edges`, with the contacts of `net` (pairs
/// i < j of p's particles).
std::vector<SizeClass> size_class_stats(const Packing& p, const std::vector<double>& edges, const ContactNetwork& net);

}  // namespace linkfem
