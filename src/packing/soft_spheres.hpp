#pragma once
/// Frictionless soft spheres in a periodic box with the harmonic overlap
/// energy of the jamming literature (O'Hern et al. 2003):
///   U = (k/2) Σ_pairs δ_ij²,  δ_ij = r_i + r_j − |x_j − x_i| when positive,
/// with k = 1 and unit masses. Lengths are in the generator's internal unit
/// (mean diameter ≈ 1), so an overlap δ is also δ/σ.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "packing/neighbor_list.hpp"

namespace linkfem {

struct SoftSpheres {
  Eigen::Vector3d box = Eigen::Vector3d::Ones();  ///< periodic box sides
  std::vector<Eigen::Vector3d> x;                 ///< centres (may leave the box between list builds)
  std::vector<Eigen::Vector3d> v;                 ///< velocities (FIRE)
  std::vector<Eigen::Vector3d> f;                 ///< forces −∂U/∂x
  std::vector<double> r;                          ///< radii
  NeighborList list;                              ///< Verlet list, built with a skin
  std::vector<Eigen::Vector3d> x_at_build;        ///< positions at the last list build
  double skin = 0.3;                              ///< Verlet skin (length)
  int threads = 1;                                ///< threads for the loops (no effect on results)
  std::int64_t builds = 0;                        ///< number of list builds so far
  int reorder_every = 8;                          ///< renumber at every k-th build (0: never)


  std::size_t size() const { return x.size(); }
  /// φ = Σ (4/3)π r³ / V.
  double packing_fraction() const;
  /// Wrap positions into [0, box) and rebuild the Verlet list. Every few
  /// builds the particles are first renumbered along a Morton curve: they
  /// drift during the quench, and neighbours far apart in memory make the
  /// force loop wait on memory (bench/RESULTS.md, "Packing generator"). The
  /// order is a function of the positions alone, so results stay reproducible.
  void rebuild();
  /// Scale positions and box by s (affine compression s < 1, expansion s > 1)
  /// and rebuild the list.
  void scale(double s);
};

/// Sums over the packing from one force evaluation (each pair counted once).
struct ForceSums {
  double energy = 0;       ///< U
  double virial = 0;       ///< Σ δ_ij |x_ij| (pressure P = virial / (3V))
  double f2 = 0;           ///< Σ |f_i|²
  double fv = 0;           ///< Σ f_i·v_i (FIRE's power)
  double v2 = 0;           ///< Σ |v_i|²
  double overlap_sum = 0;  ///< Σ δ_ij over overlapping pairs
  double overlap_max = 0;  ///< max δ_ij
  std::int64_t contacts = 0;  ///< overlapping pairs
};

/// Evaluate f = −∂U/∂x into s.f and return the sums. Deterministic: each
/// particle sums its own neighbours in list order; sums are taken per block.
/// With pair_sums false the pair sums (energy, virial, overlaps, contacts)
/// are left zero and the evaluation is about a third cheaper; f2, fv and v2
/// are always computed.
ForceSums compute_forces(SoftSpheres& s, bool pair_sums = true);

}  // namespace linkfem
