#pragma once
/// VTK XML output of the quasi-static analysis, readable by ParaView: per output
/// step OUTDIR/vtk/particles_NNNNNN.vtu (points = particles at their reference
/// positions, point data displacement, rotation, radius) and
/// OUTDIR/vtk/links_NNNNNN.vtu (one line cell per link from centre i to centre j
/// or its periodic image; cell data omega, kappa, eps_sp (local S1, S2, 0),
/// sigma (local N, S1, S2), normal e_N, periodic), and the collections
/// OUTDIR/particles.pvd and OUTDIR/links.pvd (timestep = step number).
/// The data are gathered to rank 0, which writes ASCII files: meant for the
/// small and medium cells that one looks at, not for 10⁶ links.
#include <string>
#include <vector>

#include "analysis/quasistatic.hpp"

namespace linkfem {

class VtkSeries {
 public:
  /// Collective (gathers the particles' positions to rank 0).
  VtkSeries(const Model& model, const std::string& output_dir, bool root);
  /// Collective: write the state of the solver's last committed step.
  void write(QuasiStaticSolver& solver, const StepResult& r);
  /// Write the .pvd collections (rank 0); safe to call more than once.
  void finish();

 private:
  const Model& model_;
  std::string dir_;
  bool root_;
  std::vector<std::pair<long, std::string>> particles_, links_;
  std::vector<double> positions_, radii_;  ///< of all particle nodes, rank 0 only
};

}  // namespace linkfem
