#pragma once
/// HDF5 output of the quasi-static analysis (layout: docs/hdf5.md), written
/// collectively with parallel HDF5 (MPI-IO): one file per run, each rank writing
/// its own rows (its nodes, which are contiguous in node order; its links, in
/// rank order with their global ids).
///
///  - Hdf5Results: OUTDIR/results.h5, the model (packing, links), provenance
///    (deck text, version) and one group per committed step (particle
///    displacements and rotations, link history), plus the macroscopic history.
///  - write_checkpoint / read_checkpoint: OUTDIR/checkpoint.h5, the state of the
///    last committed step, replaced atomically (FILE.tmp, then rename) so that a
///    crash while writing leaves the previous checkpoint intact.
#include <hdf5.h>

#include <string>
#include <vector>

#include "analysis/quasistatic.hpp"

namespace linkfem {

class Hdf5Results {
 public:
  /// Collective. Creates `path` with the model and the provenance. For a restart
  /// after step `resume_step` (> 0) an existing file of the same model is opened
  /// instead and the steps after resume_step are dropped from it.
  Hdf5Results(const Model& model, const std::string& path, const std::string& deck_text,
              const std::string& deck_path, long resume_step = 0);
  ~Hdf5Results();
  Hdf5Results(const Hdf5Results&) = delete;
  Hdf5Results& operator=(const Hdf5Results&) = delete;

  /// Collective: the solver's last committed step as /steps/NNNNNN and one row
  /// of /macro; then the root attribute last_step, and the file is flushed.
  void write_step(QuasiStaticSolver& solver, const StepResult& r);

 private:
  const Model& model_;
  hid_t file_ = -1;
};

/// Collective: write the restart state of the solver's last committed step to
/// `path` (written as path.tmp, closed, then renamed over path).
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
Checkpoint read_checkpoint(const std::string& path, const Model& model, QuasiStaticSolver& solver);

}  // namespace linkfem
