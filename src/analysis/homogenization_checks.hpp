#pragma once
/// The checks a homogenization's result must pass before it is reported: a D_e
/// that is singular (the links do not carry load under some macroscopic
/// strain), any reported number that is not finite, and a Love–Weber average
/// (docs/model.md §3) that disagrees with the reactions. Each throws: a wrong or
/// meaningless number never leaves with exit status 0.
#include <string>

#include "analysis/homogenization.hpp"

namespace linkfem {

/// An eigenvalue of D_e at or below this fraction of the affine bound's largest
/// (the links' own scale, k_N Σ A L / V): the network carries no load under
/// that strain. A simple cubic cell with k_S/k_N = 1e-10 (shear stiffness
/// ∝ k_S) is still above; the zero of a network that does not span the cell
/// is at the rounding level, ~1e-16.
constexpr double kSingularDe = 1e-12;

/// Relative disagreement ‖D − D_LW‖/‖D‖ beyond which the result is refused
/// (a converged solve agrees to ~1e-10), and beyond which it is warned about.
constexpr double kLoveWeberRefuse = 1e-3;
constexpr double kLoveWeberWarn = 1e-6;

/// ‖D − D_LW‖ / ‖D‖ without under- or overflow (k_N = 1e-300 gives entries
/// whose squares are 0).
double love_weber_disagreement(const Mat6& D, const Mat6& D_love_weber);

/// Throws InputError naming the strains under which D_e (symmetrised) carries
/// no load (the unit strains with D_kk ≈ 0, else the eigenvector), when its
/// smallest eigenvalue is ≤ kSingularDe of the affine bound's largest.
void check_carries_load(const Mat6& D, const Mat6& D_affine);

/// Throws std::runtime_error naming `analysis` and `name` when D or its elastic
/// constants hold NaN or ±inf.
void check_finite(const std::string& analysis, const std::string& name, const Mat6& D, const ElasticConstants& c);

/// Throws std::runtime_error when D, the Love–Weber D, the elastic constants
/// or the Love–Weber disagreement hold NaN or ±inf, or the disagreement is
/// beyond kLoveWeberRefuse; warns (collectively on `comm`) above kLoveWeberWarn.
void check_result(const HomogenizationResult& r, MPI_Comm comm);

}  // namespace linkfem
