#include "output/steps_csv.hpp"

#include <stdexcept>

namespace linkfem {

const char* StepsCsv::header() {
  return "step,segment,E_xx,E_yy,E_zz,E_yz,E_zx,E_xy,S_xx,S_yy,S_zz,S_yz,S_zx,S_xy,E_load,S_load,"
         "w_ext,w_stored,dissipated,n_damaged,n_broken,snes_its,ksp_its,cuts,increment,control,implex_error";
}

StepsCsv::StepsCsv(const std::string& path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot write '" + path + "'");
  std::fprintf(f_, "%s\n", header());
  std::fflush(f_);
}

StepsCsv::~StepsCsv() {
  if (f_) std::fclose(f_);
}

void StepsCsv::write(const StepResult& r) {
  std::fprintf(f_, "%ld,%d", r.step, r.segment);
  for (int i = 0; i < 6; ++i) std::fprintf(f_, ",%.12e", r.E[i]);
  for (int i = 0; i < 6; ++i) std::fprintf(f_, ",%.12e", r.S[i]);
  std::fprintf(f_, ",%.12e,%.12e,%.12e,%.12e,%.12e,%ld,%ld,%d,%d,%d,%.6e,%s,%.6e\n", r.E_load, r.S_load, r.w_ext,
               r.w_stored, r.dissipated, r.n_damaged, r.n_broken, r.snes_its, r.ksp_its, r.cuts, r.increment,
               r.dissipation_control ? "dissipation" : "strain", r.implex_error);
  std::fflush(f_);
}

}  // namespace linkfem
