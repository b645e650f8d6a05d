#pragma once
/// Elastic homogenization under kinematic (affine) boundary conditions, the
/// upper-bound counterpart of the periodic one (docs/model.md §2–3; the study's
/// section 3). The particles whose centres lie within `layer` of a cell face
/// move with the macroscopic strain, u = H (x − x_c), φ = ω(H), H the
/// displacement gradient of (7) and ω its skew part (a rigid rotation, which
/// the rigid-motion-consistent links carry at zero energy, so the stress is
/// that of the symmetric strain ε = sym H); the interior particles are solved
/// for. Two readings of one solve:
/// - `D`: all links of the periodic graph kept. The links through the faces
///   join two prescribed particles (checked), whose images move with the same
///   H, so the kinematic field is an admissible periodic field: D ≥ D_periodic
///   in the energy sense, and D ≤ the affine bound (21).
/// - `D_open`: only the links inside the cell (no periodic images), i.e. a
///   specimen cut out of the packing with its faces displaced. Its free
///   equations are the same (the crossing links touch prescribed DOFs only), so
///   D_open = D − (the affine contribution (21) of the crossing links): lower
///   by a surface term O(layer/C), which vanishes as N grows.
#include <string>

#include "analysis/elastic_constants.hpp"
#include "model/model.hpp"

namespace linkfem {

struct KinematicHomogenizationResult {
  Mat6 D = Mat6::Zero();               ///< Love–Weber over all links (upper bound)
  Mat6 D_open = Mat6::Zero();          ///< Love–Weber over the links inside the cell
  Mat6 D_open_reactions = Mat6::Zero();  ///< (1/V) Σ_boundary f ⊗ (x − x_c), inside links' forces
  Mat6 D_cross_affine = Mat6::Zero();  ///< (21) restricted to the links through the faces
  Mat6 D_affine = Mat6::Zero();        ///< affine bound (21), all links
  ElasticConstants constants;          ///< of sym(D)
  ElasticConstants constants_open;     ///< of sym(D_open)
  double layer = 0;                    ///< boundary layer thickness (length units)
  Index n_boundary = 0;                ///< prescribed particles
  Index n_interior = 0;                ///< solved particles
  int iterations[6] = {0, 0, 0, 0, 0, 0};
  std::string solver;
};

/// Collective. `layer`: a particle is prescribed when its centre lies within
/// `layer` (length units, ≥ 0) of a face of the cell [0, C). Throws
/// std::invalid_argument when a link through a face has a free end (the layer
/// is thinner than the longest link: then the cell is not a cut specimen), and
/// std::runtime_error when a solve does not converge.
KinematicHomogenizationResult homogenize_kinematic(const Model& model, double layer);

/// Displacement gradient of (7) for macroscopic strain E (Voigt, engineering
/// shear): u_i = H_ij x_j with H = [[Ex, Exy, 0], [0, Ey, Eyz], [Ezx, 0, Ez]].
Mat3 periodic_displacement_gradient(const Vec6& E);

}  // namespace linkfem
