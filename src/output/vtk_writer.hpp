#pragma once
/// VTK XML output of the quasi-static analysis, for ParaView (array names as
/// in scripts/h5_to_vtk.py and docs/hdf5.md "VTK"):
///  - OUTDIR/vtk/particles_NNNNNN.vtu: the particles as points at their
///    reference positions, point data displacement and rotation (Warp By
///    Vector shows the deformed cell), radius, particle_index;
///  - OUTDIR/vtk/facets_NNNNNN.vtu: each link's contact facet as a polygon
///    (output/facets.hpp), cell data damage, broken (the material's queries),
///    opening and sliding (normal and tangential jump L ε), stress (local N,
///    S1, S2), normal e_N, periodic and image (the link's periodic shift k),
///    area, length, link_id and every history variable by its name;
///  - the collections OUTDIR/particles.pvd and OUTDIR/facets.pvd (timestep =
///    step number), which after a restart in the same folder list the earlier
///    steps' files as well.
/// Appended binary data (zlib-compressed by default); gathered to rank 0.
#include <cstdint>
#include <string>
#include <vector>

#include "output/vtu_file.hpp"
#include "results/solution_view.hpp"

namespace linkfem {

class VtkSeries {
 public:
  /// Collective (gathers the particles' positions to rank 0). After a restart
  /// from step `resume_step`, the files of steps up to it already in
  /// OUTDIR/vtk start the collections.
  VtkSeries(const Model& model, const std::string& output_dir, bool root,
            VtkEncoding encoding = VtkEncoding::Zlib, long resume_step = 0);
  /// Collective: write the solution `s` of committed step `step`.
  void write(const SolutionView& s, long step);
  /// Write the .pvd collections (rank 0); safe to call more than once.
  void finish();

 private:
  const Model& model_;
  std::string dir_;
  bool root_;
  VtkEncoding encoding_;
  std::vector<std::pair<long, std::string>> particles_, facets_;
  std::vector<double> positions_, radii_;      ///< of all particle nodes, rank 0 only
  std::vector<std::int64_t> particle_index_;  ///< input particle of each node, rank 0 only
  /// The union of the materials' history names, and for each material id
  /// the column of each of its variables in that union.
  std::vector<std::string> history_names_;
  std::vector<std::pair<int, std::vector<int>>> history_columns_;
};

}  // namespace linkfem
