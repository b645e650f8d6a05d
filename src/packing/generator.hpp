#pragma once
/// Jammed periodic random close packings by simulated compression: random
/// start above jamming, FIRE minimisation of the harmonic overlap energy,
/// then decompression towards the jamming point until the overlaps are tiny
/// but the energy still does not vanish (docs/packing.md says why this
/// protocol and how it is controlled).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "packing/contacts.hpp"
#include "packing/packing.hpp"
#include "packing/size_classes.hpp"
#include "packing/size_distribution.hpp"

namespace linkfem {

struct GeneratorOptions {
  std::int64_t n = 0;             ///< number of particles (>= 16)
  std::uint64_t seed = 1;         ///< random seed: same seed and n → same packing, bit for bit
  double radius = 1.0;            ///< mean radius R (length unit of the packing)
  double polydispersity = 0.0;    ///< radii uniform in R(1 ± p), 0 <= p <= 0.3
  /// Radii from a size distribution (then `radius` and `polydispersity` are
  /// not used); equal: radius R(1 ± p) as above.
  SizeDistribution radii;
  double phi_start = 0.70;        ///< φ of the random start (above jamming)
  double overlap_target = 3e-4;   ///< stop when the mean overlap / R of the contacts is below this
  double max_overlap = 1e-3;      ///< clean-up: largest overlap / R left in the written packing
  /// The final relaxation: FIRE to an rms force below force_tol times the
  /// mean contact force, in at most max_final_iterations steps. The stages on
  /// the way stop at 1e-2. Near jamming FIRE gains slowly while φ and z hardly
  /// move (docs/packing.md), so the default bounds the cost; the report gives
  /// the residual reached.
  double force_tol = 1e-3;
  std::int64_t max_final_iterations = 3000;
  int threads = 0;                ///< 0: all hardware threads (results do not depend on it)
  /// Progress lines (every `progress_interval` seconds of wall time); nullptr: quiet.
  std::function<void(const std::string&)> progress;
  double progress_interval = 3.0;
};

/// One minimisation of the protocol.
struct GeneratorStage {
  double phi = 0;
  double energy_per_particle = 0;  ///< U/N, k = 1, lengths in mean diameters
  double mean_overlap = 0;         ///< mean overlap / R of the contacts
  double pressure = 0;             ///< virial pressure, k = 1, lengths in mean diameters
  std::int64_t iterations = 0;
  double force_residual = 0;       ///< rms force / mean contact force at the end
  bool jammed = false;             ///< energy did not vanish
  bool converged = false;          ///< reached the stage's force tolerance
  bool too_soft = false;           ///< stopped: overlaps fell far below the target (then compressed)
  bool strict = false;             ///< the stage used the final (strict) force tolerance
};

struct GeneratorReport {
  std::int64_t n = 0;
  std::uint64_t seed = 0;
  double radius = 0;               ///< R, or the mean radius of a size distribution
  std::string radii = "equal";     ///< the size distribution (SizeDistribution::describe)
  double r_min = 0, r_max = 0;     ///< smallest and largest radius of the packing
  std::vector<SizeClass> classes;  ///< φ (after clean-up) and contacts at jamming per size class
  double phi = 0;                  ///< of the written packing (after clean-up)
  double phi_jammed = 0;           ///< of the accepted jammed state (before clean-up)
  double cell = 0;                 ///< cell side C (cube)
  ContactStats jammed;             ///< contacts at jamming: overlapping pairs
  ContactStats touching;           ///< after clean-up, pairs within 2R(1 + touch_tol)
  double touch_tol = 1e-3;
  double energy_per_particle = 0;  ///< at the accepted state (k = 1, mean diameter 1)
  double pressure = 0;
  double force_residual = 0;       ///< rms force / mean contact force of the accepted state
  bool converged = false;          ///< the accepted state reached force_tol
  double cleanup_scale = 1;        ///< factor applied to positions and cell by the clean-up
  std::int64_t iterations = 0;     ///< FIRE iterations in all stages
  std::int64_t list_builds = 0;
  std::vector<GeneratorStage> stages;
  double wall_s = 0;
  double cpu_s = 0;                ///< CPU time of the process during the run (all threads)
  int threads = 1;
};

/// Make a jammed periodic packing of n spheres in a cubic cell whose side
/// follows from the reached φ. Throws InputError for bad options. `report`
/// (may be null) receives φ, coordination, rattlers, overlaps and timings.
Packing generate_packing(const GeneratorOptions& opt, GeneratorReport* report = nullptr);

/// The report as a JSON object (one line per field).
std::string report_to_json(const GeneratorReport& r);

/// A few readable lines: N, φ, z, rattlers, overlaps, time.
std::string report_summary(const GeneratorReport& r);

}  // namespace linkfem
