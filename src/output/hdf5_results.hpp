#pragma once
/// OUTDIR/results.h5 of the quasi-static analysis (layout: docs/hdf5.md),
/// written collectively with parallel HDF5 (MPI-IO): the model (packing,
/// links, facet polygons), provenance (deck text, version) and one group per
/// committed step (particle displacements and rotations; per link the history,
/// damage, broken flag, stress and displacement jump), plus the macroscopic
/// history (/macro, one dataset per field of results/step_result.hpp); and
/// OUTDIR/results.xmf (output/xdmf_writer.hpp) describing it for ParaView. Each
/// rank writes its own rows (its nodes, contiguous in node order; its links,
/// in rank order with their global ids).
#include <hdf5.h>

#include <memory>
#include <string>
#include <vector>

#include "results/solution_view.hpp"
#include "results/step_result.hpp"

namespace linkfem {

class XdmfSeries;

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

  /// Collective: the committed step `r` with the solution `s` as /steps/NNNNNN
  /// and one row of each /macro dataset; then the root attribute last_step,
  /// and the file is flushed.
  void write_step(const SolutionView& s, const StepResult& r);

  /// Collective: close the file (no more write_step()); the destructor does it too.
  void close();
  const std::string& path() const { return path_; }

  /// The steps the file holds, in order (on all ranks).
  const std::vector<long>& steps() const { return steps_; }

 private:
  const Model& model_;
  std::string path_;
  hid_t file_ = -1;
  std::vector<long> steps_;
  std::unique_ptr<XdmfSeries> xdmf_;  ///< results.xmf beside the file (rank 0)
  void start_xdmf();
};

}  // namespace linkfem
