#pragma once
/// What a committed quasi-static step leaves behind (docs/model.md §5–6), and the
/// one table of its fields that every serialisation uses: the steps.csv row
/// and its re-reading on restart, the HDF5 /macro record and step attributes,
/// and the checkpoint's last two steps. Adding a field here adds it to all.
#include <Eigen/Core>
#include <span>
#include <string>

namespace linkfem {

using Vec6 = Eigen::Matrix<double, 6, 1>;

/// What is known after a committed step. Energies are per unit cell volume.
struct StepResult {
  long step = 0;
  int segment = 0;
  Vec6 E = Vec6::Zero();  ///< global macroscopic strain (Voigt, engineering shear)
  Vec6 S = Vec6::Zero();  ///< global macroscopic stress (reactions on E / V)
  Vec6 S_frame = Vec6::Zero();  ///< Rᵀ S, stress in the load frame
  double E_load = 0, S_load = 0;  ///< driven component in the load frame
  double w_ext = 0;      ///< ∫ S·dE (trapezoidal in the steps)
  double w_stored = 0;   ///< recoverable energy Σ ½ A L (σ_N ε_N + σ_S·(ε_S − ε_Sp)) / V
  double dissipated = 0; ///< w_ext − w_stored
  /// The links' own dissipation Σ A L D / V (LinkMaterial::dissipation): the
  /// fracture energy. Less than `dissipated` by the energy a strain-driven step
  /// releases when it jumps past a snap-back; NaN if a material does not say.
  double w_links = 0;
  long n_damaged = 0;    ///< links with ω > 0
  long n_broken = 0;     ///< links the material calls broken (LinkMaterial::broken)
  int snes_its = 0, ksp_its = 0;
  int cuts = 0;          ///< rejected attempts before this step was accepted
  double increment = 0;  ///< applied increment of the driven value (or |ΔE|)
  std::string reason;    ///< SNES converged reason (not serialised)
  bool dissipation_control = false;  ///< this step was controlled by its dissipation
  /// IMPL-EX: the extrapolation error of this step (see implex_tolerance); 0 implicitly.
  double implex_error = 0;
  int corrections = 0;   ///< IMPL-EX: re-solves at the step's load to bring its error within the tolerance
};

/// One serialised field of StepResult: `components` numbers (1, or 6 in Voigt
/// order {xx, yy, zz, yz, zx, xy}), read and written as doubles.
struct StepField {
  enum class Kind { Integer, Real, Word };
  const char* name;  ///< HDF5 dataset / attribute name; CSV column (NAME_xx … for 6 components)
  int components;
  Kind kind;
  int digits;        ///< Real: digits after the point in the CSV (%.*e)
  const char* doc;   ///< meaning and unit (docs/hdf5.md)
  double (*get)(const StepResult&, int component);
  void (*set)(StepResult&, int component, double value);
  /// Word: the CSV words for 0 and 1.
  const char* words[2] = {nullptr, nullptr};
};

/// The fields, in CSV column order.
std::span<const StepField> step_fields();

/// The CSV header row (no newline) and one row (no newline) of `r`.
std::string steps_csv_header();
std::string steps_csv_row(const StepResult& r);
/// A row of a steps.csv whose header is `header` (columns found by name; a
/// column the header lacks keeps its default). False if a named column does
/// not parse.
bool parse_steps_csv_row(const std::string& header, const std::string& row, StepResult* r);

}  // namespace linkfem
