#pragma once
/// A preconditioner for a periodic cell's system, whose last rows are the six
/// frame strains (docs/model.md §3, eq. (20)): global unknowns that couple to
/// every particle with a link across the cell's boundary.
///
/// With the preconditioning matrix split as P = [A B; D C] (A: the particles,
/// C: the m ≤ 6 frame rows), it applies the exact inverse of [M B; D C], M⁻¹
/// being one application of a preconditioner of A (GAMG by default):
///   y = M⁻¹ r_A,  s = S⁻¹ (r_C − D y),  z = (y − W s, s),
/// with W = M⁻¹ B and the m × m Schur complement S = C − D W made at set-up
/// from m applications of M⁻¹. The frame strains are thus treated exactly
/// while each application costs one cycle of the particle preconditioner and
/// m vector updates. For a symmetric P and a symmetric M⁻¹ the operator is
/// symmetric, so CG applies.
#include <petscksp.h>

#include <string>

namespace linkfem {

/// Makes pc a PCSHELL of this kind. particles and frame: the rows of A and C
/// (each rank its own, the frame rows on one rank); near_null: for A (may be
/// null); inner_prefix: the options prefix of the particle preconditioner's
/// KSP (a preonly KSP; `-<prefix>pc_type` chooses its PC).
void use_frame_schur_preconditioner(PC pc, IS particles, IS frame, MatNullSpace near_null,
                                    const std::string& inner_prefix);

/// The shell's name for solver descriptions.
inline constexpr const char* kFrameSchurName = "frame Schur complement";

}  // namespace linkfem
