#pragma once
/// The affine field of a macroscopic strain increment on the particle DOFs: the
/// quasi-static predictor. A step that changes E only on the control node puts
/// the whole increment into the links that cross the cell boundary (their image
/// moves by T_E(k∘C) · ΔE, a cell length's worth), so in a large cell those
/// links start Newton far past their elastic limit; the affine field spreads ΔE
/// over every link instead (docs/model.md (7)).
#include <petscvec.h>

#include "elements/macro_strain.hpp"
#include "model/model.hpp"

namespace linkfem {

/// Adds to the owned particle DOFs of x (laid out 6 per node, the control node
/// last and untouched) the displacement T_E(X − X_pinned) · dE and the rotation
/// macro_spin(dE), X the node's position; the pinned particle does not move.
void add_affine_field(const Model& m, Vec x, const Vec6& dE);

}  // namespace linkfem
