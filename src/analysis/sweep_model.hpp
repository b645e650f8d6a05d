#pragma once
/// Building blocks shared by the micro–macro sweep and the calibration: cached
/// generated packings, an elastic model input for one (packing, I_R), and the
/// swap of the link material on a built model (the link graph, the elements and
/// the DOF layout do not depend on k_N, k_S, so one Model serves every k_S/k_N).
#include <mpi.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "materials/link_material.hpp"
#include "model/model.hpp"
#include "model/model_input.hpp"
#include "packing/packing.hpp"

namespace linkfem {

/// Where the packings of a study come from: generated (n, seed, radius), cached
/// as text files in `cache_dir` (empty: no cache), or read from `file`.
struct PackingSource {
  std::int64_t n = 0;
  std::uint64_t seed = 1;
  double radius = 1.0;
  std::string file;        ///< non-empty: read this file instead of generating
  std::string cache_dir;   ///< folder for generated packings (created if missing)
  int threads = 0;         ///< generator threads (0: all; the packing does not depend on it)
};

/// File name of the cached packing of (n, seed, radius) inside the cache folder.
std::string cached_packing_path(const std::string& cache_dir, std::int64_t n, std::uint64_t seed, double radius);

/// A study's packing, held whole on rank 0 only: build_model deals it out to the
/// ranks, so no other rank keeps a copy of size N. What every rank needs to
/// know of it comes with it.
struct StudyPacking {
  Packing packing;                                ///< rank 0; empty on the others
  std::int64_t n = 0;                             ///< particles (every rank)
  double r_max = 0;                               ///< largest radius (every rank)
  Eigen::Vector3d cell = Eigen::Vector3d::Zero();  ///< cell sides (every rank)
};

/// Collective. The packing of `src`, on rank 0: read from `src.file`, else from
/// the cache if present, else generated (and written to the cache, and read
/// back, so that a cached and a fresh run see the same numbers). `generated`
/// (may be null) is set on every rank when it had to be generated. Any failure
/// is thrown on every rank as an InputError.
StudyPacking obtain_packing(const PackingSource& src, MPI_Comm comm, bool* generated = nullptr);

/// Model input for elastic homogenization: links by the rule L ≤ 2·I_R·R
/// (default facet area π R², (1)), material 1 = LinkElastic(kn, ks) (12)–(13).
ModelInput elastic_model_input(const Packing& p, double ratio, double kn, double ks, const std::string& source,
                               const std::string& geometry = "sphere");

/// Smallest cell side needed for I_R: the link search refuses 2·I_R·r_max ≥ min C.
/// Returns an explanation when `p` is too small for `ratio`, else nullopt.
std::optional<std::string> too_small_for_ratio(const StudyPacking& p, double ratio);

/// Replace the material of every link (and of every material slot) of `m` by
/// LinkElastic(kn, ks). Valid because linear elastic links carry no history.
void set_elastic_links(Model& m, double kn, double ks);

}  // namespace linkfem
