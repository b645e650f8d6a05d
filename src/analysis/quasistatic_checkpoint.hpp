#pragma once
/// OUTDIR/checkpoint.h5 of the quasi-static analysis (layout: docs/hdf5.md):
/// the state of the last committed step, written collectively with parallel
/// HDF5 and replaced atomically (FILE.tmp, then rename) so that a crash while
/// writing leaves the previous checkpoint intact.
#include <hdf5.h>

#include <span>
#include <string>
#include <vector>

#include "analysis/quasistatic.hpp"

namespace linkfem {

/// What a checkpoint holds, as plain data of this rank.
struct CheckpointState {
  const Model& model;
  const QuasiStaticProgress& progress;
  std::span<const double> xc, xp;  ///< this rank's rows of the last two committed unknowns x
  const HistoryStore& history;     ///< committed history and the one a step before
};

/// Collective: write `state` to `path` (written as path.tmp, closed, then renamed over path).
void write_checkpoint(const std::string& path, const CheckpointState& state, const std::string& deck_text);
/// The same, of the solver's last committed step.
void write_checkpoint(const std::string& path, QuasiStaticSolver& solver, const std::string& deck_text);

/// The restart state for this rank, in the solver's layout (see QuasiStaticSolver::restore).
struct Checkpoint {
  QuasiStaticProgress progress;
  std::vector<double> xc, xp;   ///< this rank's rows of the unknowns (6 per owned node)
  std::vector<double> history;  ///< committed history of this rank's links
  std::vector<double> previous_history;  ///< the one committed a step before (empty: not in the file)
  std::string deck_text;        ///< of the run that wrote it
  bool own_rows_only = false;   ///< same partition as the writer: each rank read only its rows
};

/// Collective: read a checkpoint written by write_checkpoint for `model` (nodes
/// are matched by input particle index, links by global id, so any number of
/// ranks may read it). Throws InputError when the file is not a checkpoint of
/// this model.
Checkpoint read_checkpoint(const std::string& path, const Model& model);
/// The same checks and reads from a file already open (any driver: the fuzzer
/// passes an in-memory image through the core driver); `path` names it in
/// messages. Leaves no object of `file` open, and `file` itself open.
Checkpoint read_checkpoint(hid_t file, const std::string& path, const Model& model);

}  // namespace linkfem
