#pragma once
/// OUTDIR/crack.png at the end of a quasi-static run: scripts/plot_crack.py
/// (python3 with matplotlib and h5py) draws the broken facets of the last
/// step of results.h5. A missing python, package or script costs a warning,
/// never the run.
#include <string>

namespace linkfem {

/// Draw `png` from the closed results file `results_h5` (rank 0 only).
/// Returns false, after a warning on stderr, when it could not.
bool draw_crack_picture(const std::string& results_h5, const std::string& png);

}  // namespace linkfem
