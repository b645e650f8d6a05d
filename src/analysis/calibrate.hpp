#pragma once
/// Calibration of the link stiffnesses (docs/model.md (17)–(20)): E/k_N and ν of the
/// homogenized cell depend on k_S/k_N and I_R only, so a 1-D root find in
/// k_S/k_N (ν decreases with it) gives the shear ratio, and k_N = E / (E/k_N).
/// The numbers are averages over several packings (seeds); a final
/// homogenization on a fresh seed checks the result.
#include <mpi.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace linkfem {

struct CalibrateOptions {
  double E = 0;                   ///< target Young's modulus (any stress unit; k_N comes out in it)
  double nu = 0;                  ///< target Poisson's ratio
  double ratio = 1.3;             ///< interaction ratio I_R (geometry sphere)
  std::string geometry = "sphere";  ///< facets: "sphere" or "power" (docs/packing.md, "Facet geometry")
  std::int64_t n = 400;           ///< particles per packing
  int seeds = 3;                  ///< packings averaged (seeds first_seed … first_seed + seeds − 1)
  std::uint64_t first_seed = 1;
  double radius = 1.0;
  std::string cache_dir;          ///< generated packings are kept here (empty: none)
  /// Instead of generating: calibrate on these packing files and check on `check_packing`.
  std::vector<std::string> packing_files;
  std::string check_packing;
  int threads = 0;
  double ksr_min = 1e-4, ksr_max = 1e4;  ///< search range of k_S/k_N
  double nu_tol = 1e-4;           ///< |ν̄(k_S/k_N) − ν| at the root
  std::function<void(const std::string&)> progress;  ///< root only; may be null
};

struct CalibrationCheck {
  std::uint64_t seed = 0;  ///< a seed not used in the calibration (0: check_packing was used)
  double E = 0, nu = 0;
  double E_error = 0;      ///< (E − E_target) / E_target
  double nu_error = 0;     ///< ν − ν_target
};

struct CalibrationResult {
  bool reachable = false;
  std::string message;     ///< why not reachable, and what to do instead
  double nu_min = 0, nu_max = 0;  ///< ν̄ at ksr_max and ksr_min (NaN where not evaluated)
  std::optional<double> suggested_ratio;  ///< an I_R that reaches the target ν
  double ksr = 0, kn = 0, ks = 0;
  double E_over_kn = 0;    ///< mean over seeds at ksr
  double E = 0, nu = 0;    ///< predicted (mean over seeds)
  double E_std = 0, nu_std = 0;  ///< sample standard deviation over seeds
  int evaluations = 0;     ///< values of k_S/k_N evaluated (each on all seeds)
  std::int64_t n = 0;      ///< particles in the (first) packing
  CalibrationCheck check;
};

/// Collective. Throws InputError for bad options (E ≤ 0, a ν no isotropic solid
/// has, too few particles for I_R); an in-range but unreachable ν is reported
/// in the result (reachable = false), not thrown.
CalibrationResult calibrate(const CalibrateOptions& opt, MPI_Comm comm);

}  // namespace linkfem
