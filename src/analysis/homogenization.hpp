#pragma once
/// Elastic homogenization (docs/model.md §3): six load cases, one unit component of E
/// each; reactions on the E DOFs / V = columns of D_e (in the energy form
/// x_iᵀ K x_k / V, equal to the reactions at the exact solution and quadratic in
/// the solver's error), checked against the Love–Weber average σ = (1/V) Σ f ⊗ l.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "analysis/elastic_constants.hpp"
#include "model/model.hpp"

namespace linkfem {

struct HomogenizationResult {
  Mat6 D = Mat6::Zero();              ///< from the reactions, in the energy form x_iᵀ K x_k / V
  Mat6 D_love_weber = Mat6::Zero();   ///< from the link forces
  Mat6 D_affine = Mat6::Zero();       ///< affine bound (21)
  double love_weber_disagreement = 0; ///< ‖D − D_love_weber‖ / ‖D‖
  ElasticConstants constants;
  AnalyticEstimate analytic;          ///< (26)–(27) for the links' k_N, k_S
  double sum_area_length = 0;         ///< Σ A_c L_c
  long zero_energy_modes = -1;        ///< nullity of the constrained K (-1: not counted)
  std::vector<Index> mechanism_particles;  ///< input indices of particles in those modes (first 100)
  int iterations[6] = {0, 0, 0, 0, 0, 0};
  double matrix_nonzeros = 0;         ///< stored entries of K (global)
  double matrix_mallocs = 0;          ///< mallocs during assembly: 0 = exact preallocation
  std::string solver;
  std::map<std::string, double> timings;
  /// Peak resident memory (MiB): "peak_rss_max_rank", "peak_rss_sum", "ranks"
  /// at the end of homogenize() (before any hardware-bound measurement); the
  /// analysis adds its set-up's peak.
  std::map<std::string, double> memory;
  /// With -linkfem_hardware_bound: the phases against the memory bandwidth
  /// measured in the same run (analysis/hardware_bound.hpp); else empty.
  std::map<std::string, double> hardware;
};

/// Collective. Throws std::runtime_error if a solve does not converge or a
/// result is not finite, InputError if the links carry no load under some
/// strain (analysis/homogenization_checks.hpp).
/// `progress` (if set) receives one line per phase and load case, for long runs.
HomogenizationResult homogenize(const Model& model,
                                const std::function<void(const std::string&)>& progress = nullptr);

class HomogenizationOperators;  // analysis/homogenization_operators.hpp

/// As homogenize(model), with the matrices and the solver kept in `ops` (made
/// for this model): a later call after a change of the link materials only
/// (same link graph, e.g. a k_S/k_N sweep) refills their values and lets the
/// solver reuse its pattern-dependent set-up. The results are those of
/// homogenize(model) to the solver's tolerance. Collective.
HomogenizationResult homogenize(const Model& model, HomogenizationOperators& ops,
                                const std::function<void(const std::string&)>& progress = nullptr);

}  // namespace linkfem
