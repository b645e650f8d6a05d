#pragma once
/// Contacts of a packing: coordination, rattlers and the distribution of the
/// gaps of (nearly) touching pairs.
#include <cstdint>
#include <vector>

#include "packing/packing.hpp"

namespace linkfem {

/// One bin of the gap distribution: pairs with lo <= d/(r_i + r_j) − 1 < hi.
struct GapBin {
  double lo = 0, hi = 0;
  std::int64_t count = 0;
};

struct ContactStats {
  std::int64_t particles = 0;
  std::int64_t contacts = 0;       ///< pairs with d <= (r_i + r_j)(1 + touch_tol)
  double z_all = 0;                ///< 2 contacts / N (rattlers included)
  std::int64_t rattlers = 0;       ///< particles left with < 4 contacts when removed iteratively
  double z_nonrattler = 0;         ///< mean contacts of the others (isostatic jamming: ≈ 6)
  double mean_overlap = 0;         ///< mean of max(0, r_i + r_j − d) / R_ij over contacts, R_ij = (r_i + r_j)/2
  double max_overlap = 0;          ///< largest overlap / R_ij over all pairs
  double min_distance_ratio = 0;   ///< min d / (r_i + r_j) over all pairs (1 = touching)
  std::vector<GapBin> gaps;        ///< decade bins of d/(r_i+r_j) − 1 over the contacts
};

/// The contact network behind ContactStats: the pairs (i < j) and which
/// particles are rattlers.
struct ContactNetwork {
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  std::vector<bool> rattler;
};

/// Contacts with the tolerance `touch_tol` on the relative gap (0: only
/// touching or overlapping pairs). Rattlers are particles with fewer than
/// d + 1 = 4 contacts, removed one after another until every remaining
/// particle has at least 4 (their removal can make new rattlers). Periodic
/// minimum image; requires 2 r_max (1 + touch_tol) below half the cell.
/// `network` (may be null) receives the pairs and the rattlers.
ContactStats contact_stats(const Packing& p, double touch_tol, int threads = 1, ContactNetwork* network = nullptr);

/// Indices of the rattlers of a contact network given as pairs (i, j).
std::vector<bool> find_rattlers(std::size_t n, const std::vector<std::pair<std::int32_t, std::int32_t>>& pairs);

}  // namespace linkfem
