#pragma once
/// Energy minimisation of soft spheres by FIRE (Bitzek et al. 2006, with the
/// back-step of Guénolé et al. 2020): damped dynamics that mixes the velocity
/// towards the force and resets on uphill motion.
#include <cstdint>
#include <functional>

#include "packing/soft_spheres.hpp"

namespace linkfem {

struct FireOptions {
  double dt0 = 0.05;          ///< first time step (units √(m/k) with σ ≈ 1)
  double dt_max = 0.4;        ///< largest step; below the 2/√λ_max stability limit of a dense packing
  // Mixing and delay as recommended for FIRE 2.0 by Guénolé et al. (2020): fewer
  // steps to the same tolerances than the original 0.1 and 5 (bench/RESULTS.md,
  // "Packing generator: memory and FIRE parameters").
  double alpha0 = 0.25;       ///< initial mixing
  double f_inc = 1.1, f_dec = 0.5, f_alpha = 0.99;
  int n_delay = 20;           ///< downhill steps before dt may grow
  /// Converged (jammed) when the rms force is below force_tol times the mean
  /// contact force, which makes the test independent of the distance to jamming.
  double force_tol = 1e-6;
  /// Unjammed when the energy per particle falls below this (k = 1, σ ≈ 1):
  /// overlaps of order 1e-10 σ, far below any jammed state the protocol keeps.
  double unjammed_energy = 1e-20;
  std::int64_t max_iterations = 2'000'000;
  /// The pair sums of the force loop (energy, overlaps, contacts: a third
  /// of an evaluation) are taken every check_every steps; the unjammed and
  /// too-soft tests are made on those steps, the force test on every step
  /// with the mean contact force of the last of them.
  std::int64_t check_every = 10;
  /// Stop early ("too soft") when the mean overlap of the contacts, in mean
  /// diameters, falls below this: the packing is then so close to unjamming
  /// that relaxing it further costs far more than compressing it a little.
  /// 0: never.
  double min_mean_overlap = 0;
  /// Called every `report_every` iterations (progress; a multiple of
  /// check_every, the steps that have the pair sums), may be empty. The
  /// generator's callback prints only every few seconds; asking often keeps
  /// that true at N = 1e6, where a step takes ~0.1 s.
  std::function<void(std::int64_t, const ForceSums&)> on_report;
  std::int64_t report_every = 10;
};

struct FireResult {
  ForceSums sums;               ///< f2, fv, v2 at the last evaluation; the pair sums at the last step that took them (at most check_every − 1 before)
  std::int64_t iterations = 0;  ///< force evaluations
  bool converged = false;       ///< jammed minimum reached within force_tol
  bool unjammed = false;        ///< energy vanished: no jammed state at this φ
  bool too_soft = false;        ///< stopped by min_mean_overlap
};

/// Minimise U at fixed box from the current positions (velocities reset).
FireResult fire_minimize(SoftSpheres& s, const FireOptions& opt);

}  // namespace linkfem
