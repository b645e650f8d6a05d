#pragma once
/// LinkFEM's own options in the PETSc options database (-linkfem_*), each
/// declared once here: its name, value, default, range and help. The code
/// that steers by an option reads it with read_option() on its declaration,
/// and the reference (`linkfem --list --markdown`) and the check of a command
/// line before any work (app/linkfem_options.hpp) are made from the same
/// declarations, so the documented default is the one the code uses.
#include <petscsys.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace linkfem {

struct BoolOption {
  const char* name;
  bool fallback;  ///< the value without the option (above true_up_to_dofs when that is set)
  const char* help;
  /// >= 0: without the option, true for a system of at most this many DOFs.
  std::int64_t true_up_to_dofs = -1;
};

struct IntegerOption {
  const char* name;
  std::optional<PetscInt> fallback;  ///< the value without the option; none: `unset` says what happens
  PetscInt min, max;                 ///< the closed range allowed
  const char* value;                 ///< the value's placeholder in the reference
  const char* help;
  const char* unset = "";
};

struct RealOption {
  const char* name;
  double fallback;
  double min, max;  ///< allowed: min < x <= max (min excluded: a shift or scale that must stay positive)
  const char* value;
  const char* help;
};

struct WordOption {
  const char* name;
  const char* fallback;
  std::span<const char* const> words;  ///< the values allowed
  const char* help;
};

namespace opts {

inline constexpr const char* kPartitionWords[] = {"metis", "ptscotch", "contiguous"};
inline constexpr WordOption partition{"-linkfem_partition", "metis", kPartitionWords,
                                      "partitioner of the particles over the ranks (docs/parallel.md)"};
// The relative diagonal shift of the stabilised preconditioner (fem/linear_solver.hpp):
// it must stay small against 1 or the preconditioner no longer resembles K.
inline constexpr RealOption stabilization{
    "-linkfem_stabilization", 1e-8, 0, 0.1, "EPS",
    "relative shift ε·S of the preconditioning matrix that keeps the zero-energy modes (docs/architecture.md)"};
// Counting needs a sparse LDLᵀ factorisation (O(N²) in 3D): on by default for small cells only.
inline constexpr BoolOption count_modes{
    "-linkfem_count_modes", false,
    "count the zero-energy modes (a sparse factorisation) in a homogenization; sweep and calibrate count only "
    "when it is given (or with sweep's --count-modes)",
    3000};
inline constexpr BoolOption hardware_bound{
    "-linkfem_hardware_bound", false,
    "a homogenization measures the memory bandwidth and one SpMV and reports its phases in those units"};
inline constexpr BoolOption sweep_reuse{
    "-linkfem_sweep_reuse", true,
    "a sweep keeps the link graph, matrices and solver set-up of a (packing, I_R) for all k_S/k_N"};
inline constexpr IntegerOption stop_after_step{
    "-linkfem_stop_after_step", std::nullopt, 1, 2147483647, "K",
    "end a quasistatic run after step K's outputs and checkpoint, as an interruption would (tests)", "never"};

}  // namespace opts

using AnyOption = std::variant<const BoolOption*, const IntegerOption*, const RealOption*, const WordOption*>;

/// Every declared option, in the order of the reference.
const std::vector<AnyOption>& linkfem_options();

const char* option_name(const AnyOption& o);

/// "an integer in [1, 9]", "a number in (0, 0.1]"; empty for a boolean or a word.
std::string option_range(const AnyOption& o);

/// Throws InputError unless `value` (a command line's word; empty: none) is
/// one the option accepts.
void check_option_value(const AnyOption& o, const std::string& value);

/// The option's value in PETSc's options database, or its fallback; InputError
/// for a value the declaration does not allow.
bool read_option(const BoolOption& o);
/// For an option with a size rule (true_up_to_dofs): the fallback for a system of `dofs` DOFs.
bool read_option(const BoolOption& o, std::int64_t dofs);
std::optional<PetscInt> read_option(const IntegerOption& o);
double read_option(const RealOption& o);
std::string read_option(const WordOption& o);

/// The value without the option (the fallback, or the size rule's value at `dofs`).
bool option_fallback(const BoolOption& o, std::int64_t dofs);

}  // namespace linkfem
