#pragma once
/// VTK XML output of the quasi-static analysis, readable by ParaView: per output
/// step OUTDIR/vtk/particles_NNNNNN.vtu (points = particles at their reference
/// positions, point data displacement, rotation, radius) and
/// OUTDIR/vtk/links_NNNNNN.vtu (one line cell per link from centre i to centre j
/// or its periodic image; cell data: every history variable by its name, the
/// material's damage, inelastic_strain and broken, sigma (local N, S1, S2),
/// normal e_N, periodic), and the collections OUTDIR/particles.pvd and
/// OUTDIR/links.pvd (timestep = step number). The data are gathered to rank 0.
#include <string>
#include <vector>

#include "results/solution_view.hpp"

namespace linkfem {

class VtkSeries {
 public:
  /// Collective (gathers the particles' positions to rank 0).
  VtkSeries(const Model& model, const std::string& output_dir, bool root);
  /// Collective: write the solution `s` of committed step `step`.
  void write(const SolutionView& s, long step);
  /// Write the .pvd collections (rank 0); safe to call more than once.
  void finish();

 private:
  const Model& model_;
  std::string dir_;
  bool root_;
  std::vector<std::pair<long, std::string>> particles_, links_;
  std::vector<double> positions_, radii_;  ///< of all particle nodes, rank 0 only
  /// The union of the materials' history names, and for each material id
  /// the column of each of its variables in that union.
  std::vector<std::string> history_names_;
  std::vector<std::pair<int, std::vector<int>>> history_columns_;
};

}  // namespace linkfem
