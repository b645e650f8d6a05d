#pragma once
/// Micro–macro parametric study (docs/model.md §3–4): over N, seeds, I_R and k_S/k_N,
/// obtain the packings, homogenize, append one CSV row per run. One Model per
/// (packing, I_R) serves every k_S/k_N (only the link material is swapped).
/// Resumable: rows already in the CSV (same key) are not recomputed. With reuse
/// on, the matrices and the solver set-up of one model also serve every k_S/k_N
/// (src/analysis/homogenization_operators.hpp). The command line (`linkfem
/// sweep`) and the deck (`Analysis sweep`) fill the same SweepOptions and call
/// the same functions below.
#include <mpi.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "util/linkfem_option.hpp"
#include "util/progress_line.hpp"

namespace linkfem {

struct SweepOptions {
  std::vector<std::int64_t> n;            ///< particle counts (generated packings)
  std::vector<std::uint64_t> seeds;       ///< generator seeds
  std::vector<std::string> packing_files; ///< instead of n × seeds: these files (seed = 1-based index)
  std::vector<double> ratios;             ///< interaction ratios I_R ≥ 1
  std::vector<double> ksr;                ///< k_S / k_N values
  double kn = 1.0;                        ///< k_N (the CSV's stresses are in its unit)
  double radius = 1.0;                    ///< particle radius of generated packings
  std::string csv;                        ///< output CSV (appended to when resuming)
  std::string cache_dir;                  ///< generated packings are kept here
  int threads = 0;                        ///< generator threads
  bool count_modes = false;               ///< count zero-energy modes in every run (slow)
  bool reuse = opts::sweep_reuse.fallback;  ///< reuse matrices and solver set-up across k_S/k_N
  /// Root only, each may be null: lines that stay (a run skipped, and why) and
  /// the state of the sweep (the run done last, the fraction of all runs).
  std::function<void(const std::string&)> notice;
  std::function<void(const ProgressState&)> progress;
};

struct SweepSummary {
  long total = 0;      ///< combinations requested
  long done = 0;       ///< computed in this call
  long resumed = 0;    ///< found in the CSV already
  long skipped = 0;    ///< impossible (cell too small for I_R, no links) or failed (solver) runs
  double wall_s = 0;
};

/// Collective. Throws InputError for bad options or a CSV with other columns.
SweepSummary run_sweep(const SweepOptions& opt, MPI_Comm comm);

/// The cache folder a front end uses when none is given: CSV's folder/packings.
std::string default_cache_dir(const std::string& csv);

/// The PETSc options that steer a sweep, applied by both front ends before
/// run_sweep: -linkfem_sweep_reuse sets opt.reuse (its declared default without it); opt.count_modes sets
/// -linkfem_count_modes (read by homogenize()) unless that option is given.
void apply_sweep_petsc_options(SweepOptions& opt);

/// "sweep: 4 runs: 4 computed, 0 already in s.csv, 0 skipped (impossible or failed); 1.2 s"
std::string sweep_summary_line(const SweepSummary& s, const std::string& csv);

}  // namespace linkfem
