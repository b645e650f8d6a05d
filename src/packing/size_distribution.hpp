#pragma once
/// Particle size distributions of the generator (docs/packing.md, "Size
/// distributions"): equal radii, uniform radii, a truncated lognormal, a
/// Fuller grading curve or a sieve table. Grading curves are given by volume
/// (the fraction passing a sieve is a fraction of the solid volume) and are
/// sampled by number, from the number density derived in docs/derivations.md
/// ("Sampling a grading curve by number").
#include <string>
#include <vector>

#include "packing/rng.hpp"
#include "util/error.hpp"

namespace linkfem {

struct SizeDistribution {
  enum class Kind { equal, uniform, lognormal, fuller, sieve };
  Kind kind = Kind::equal;
  /// uniform: rmin, rmax (radii); lognormal: median radius, sigma of ln R;
  /// fuller: dmin, dmax (diameters), q.
  double a = 0, b = 0, q = 0.5;
  /// sieve: sizes (diameters, increasing) and the volume fraction passing each.
  std::vector<double> sieve_d, sieve_passing;
  std::string sieve_file;  ///< where the table came from (for the report)

  bool equal() const { return kind == Kind::equal; }
  /// Smallest and largest radius the distribution can give.
  double radius_min() const;
  double radius_max() const;
  /// One radius, by number, from `rng` (a fixed number of draws per kind,
  /// except the lognormal's rejection of tails beyond 3 sigma).
  double sample_radius(PackingRng& rng) const;
  /// Closed-form number moment E[R^k] (docs/derivations.md).
  double radius_moment(int k) const;
  /// "fuller dmin 1 dmax 4 q 0.5": the distribution as the deck writes it.
  std::string describe() const;
};

/// The lognormal is cut at median·exp(±kLognormalCut·sigma), so the size
/// ratio is bounded (the cell list's cells follow the largest diameter).
constexpr double kLognormalCut = 3.0;
/// Largest rmax/rmin accepted: every list cell is sized by the largest
/// diameter, so a build visits ~ratio³ small particles per small particle.
constexpr double kMaxSizeRatio = 20.0;

/// Throws InputError (`where` names the option or record) for parameters out
/// of range: non-positive sizes, rmin > rmax, q outside (0, 3), a size ratio
/// above kMaxSizeRatio.
void check_size_distribution(const SizeDistribution& d, const std::string& where);

/// `uniform RMIN RMAX | lognormal MEDIAN SIGMA | fuller DMIN DMAX [Q] | sieve FILE | equal`
/// (words separated by blanks or commas): the value of `pack --radii` and of
/// the deck's `Packing generate ... radii "..."`. The sieve table is not read
/// here (see parse_sieve_table); the result is checked except for the table.
/// `where` starts the error messages.
SizeDistribution parse_radii_spec(const std::string& spec, const std::string& where);

/// Read a sieve table: lines `size passing` (a diameter and the fraction of the
/// volume passing it, in [0, 1]), `#` comments and blank lines ignored, sizes
/// strictly increasing, passing non-decreasing and rising over the table.
/// InputError at name:line:col otherwise. Fills d.sieve_d and d.sieve_passing.
void parse_sieve_table(const std::string& text, const std::string& name, SizeDistribution& d);

}  // namespace linkfem
