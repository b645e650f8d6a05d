#pragma once
/// OUTDIR/steps.csv of the quasi-static analysis: a header row, then one row
/// per committed step, flushed at once so that an interrupted run keeps every
/// step it finished. Strains and stresses: global frame, Voigt order
/// {xx, yy, zz, yz, zx, xy}, engineering shear; energies per unit cell volume.
#include <cstdio>
#include <string>

#include "analysis/quasistatic.hpp"

namespace linkfem {

class StepsCsv {
 public:
  /// Creates (truncates) the file and writes the header. Throws std::runtime_error.
  explicit StepsCsv(const std::string& path);
  ~StepsCsv();
  StepsCsv(const StepsCsv&) = delete;
  StepsCsv& operator=(const StepsCsv&) = delete;
  void write(const StepResult& r);
  /// The column names, in order.
  static const char* header();

 private:
  std::FILE* f_ = nullptr;
};

}  // namespace linkfem
