#pragma once
/// Detection of NaN and ±inf in distributed quantities, and the words that name
/// where one sits (issue "bad numerics": a non-finite residual or solution stops
/// the step with a message naming the step and the quantity, instead of being
/// solved into garbage). Every function here that takes a Vec, a Mat or an
/// Assembler is collective and returns the same answer on every rank, so the
/// callers can branch on it without a deadlock.
#include <string>

#include "fem/assembler.hpp"
#include "fem/petsc_handles.hpp"
#include "model/model.hpp"

namespace linkfem {

/// The first (lowest global row) non-finite entry of a distributed quantity.
struct NonFiniteEntry {
  PetscInt row = -1;  ///< global row; -1: every entry is finite
  double value = 0;   ///< the entry (NaN or ±inf)
  bool found() const { return row >= 0; }
};

/// Collective over v's communicator: the lowest global row of v holding NaN or ±inf.
NonFiniteEntry find_nonfinite(Vec v);

/// Collective over A's communicator: the lowest global row of A with a stored
/// NaN or ±inf (value: that entry). O(nonzeros of this rank's rows).
NonFiniteEntry find_nonfinite(Mat A);

/// What a global DOF row stands for.
enum class DofMeaning {
  Displacement,  ///< particle u, v, w, φx, φy, φz; control node: macroscopic strain ε (Voigt)
  Force,         ///< particle f_x, f_y, f_z, m_x, m_y, m_z; control node: macroscopic stress × V
};

/// Voigt component name: 0..5 → "xx", "yy", "zz", "yz", "zx", "xy".
const char* voigt_name(int k);

/// "particle 12 (input index), u" / "macroscopic strain ε_xy" for a global row
/// of the model's DOF layout (6 per node, the control node last). Collective
/// over the model's communicator (the row's owner knows the particle).
std::string dof_description(const Model& m, PetscInt row, DofMeaning meaning);

/// "nan", "inf" or "-inf" (or the number, for a finite value).
std::string value_word(double v);

/// Collective: the first link (lowest Model::links global_id over all ranks)
/// whose stress at displacement u is not finite, described as
/// "link 17 (particles 3–9): strain (…), stress (nan, …)"; "" when all are
/// finite. Runs Assembler::for_each_link (so it rewrites the trial history
/// with what u gives, which is what the assembly at u wrote anyway).
std::string nonfinite_link_stress(Assembler& a, Vec u);

/// Collects, link by link, the first non-finite stress that a caller's own
/// Assembler::for_each_link pass meets, so the check costs no second pass.
class NonFiniteLinkFinder {
 public:
  explicit NonFiniteLinkFinder(const Model& m) : model_(m) {}
  /// Look at one link's state (cheap; call for every visited link).
  void visit(const LinkState& ls);
  /// Collective: as nonfinite_link_stress(), for the links visited on all ranks.
  std::string describe() const;

 private:
  const Model& model_;
  const ModelLink* first_ = nullptr;
  Vec3 strain_ = Vec3::Zero(), stress_ = Vec3::Zero();
};

}  // namespace linkfem
