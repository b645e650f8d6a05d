#pragma once
/// OUTDIR/steps.csv of the quasi-static analysis: a header row, then one row
/// per committed step, flushed at once so that an interrupted run keeps every
/// step it finished. Columns: the fields of results/step_result.hpp, in order.
/// Strains and stresses: global frame, Voigt order {xx, yy, zz, yz, zx, xy},
/// engineering shear; energies per unit cell volume.
#include <cstdio>
#include <string>
#include <vector>

#include "results/step_result.hpp"

namespace linkfem {

class StepsCsv {
 public:
  /// Creates (truncates) the file and writes the header. Throws std::runtime_error.
  explicit StepsCsv(const std::string& path);
  ~StepsCsv();
  StepsCsv(const StepsCsv&) = delete;
  StepsCsv& operator=(const StepsCsv&) = delete;
  void write(const StepResult& r);

 private:
  std::FILE* f_ = nullptr;
};

/// The rows of an earlier steps.csv up to `last_step` (every number is printed
/// with fewer digits than a double holds, so writing them again gives the same
/// text). Empty when there is no such file; reading stops at a row that does
/// not parse.
std::vector<StepResult> read_steps_csv(const std::string& path, long last_step);

}  // namespace linkfem
