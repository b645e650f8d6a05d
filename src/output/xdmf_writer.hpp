#pragma once
/// OUTDIR/results.xmf beside results.h5: an XDMF description of the results
/// file (the convention by which ParaView and VisIt open HDF5 directly) as a
/// time series, one spatial collection per step of a "particles" grid (points,
/// displacement and rotation vectors) and a "facets" grid (each link's facet
/// polygon with its cell data), named as the VTK output (docs/hdf5.md "VTK").
/// The data stay in results.h5: the XDMF file only points into it.
/// Each step is appended in place (the closing tags rewritten), so a long run
/// pays O(1) per step.
#include <cstdio>
#include <string>
#include <vector>

namespace linkfem {

struct XdmfLayout {
  std::string h5_name;    ///< the results file, relative to the .xmf (results.h5)
  long n_particles = 0;
  long n_links = 0;
  int facet_vertices = 6;
  /// The names of the columns of /steps/*/history (a column whose name
  /// differs between materials is called history_K).
  std::vector<std::string> history_columns;
};

class XdmfSeries {
 public:
  /// Creates `path` listing `steps` (the steps results.h5 already holds).
  /// Throws std::runtime_error when it cannot write.
  XdmfSeries(const std::string& path, XdmfLayout layout, const std::vector<long>& steps);
  /// Append step `step` (its group /steps/NNNNNN complete in results.h5).
  void add_step(long step);

 private:
  std::string grids(long step) const;
  std::string path_;
  XdmfLayout layout_;
};

}  // namespace linkfem
