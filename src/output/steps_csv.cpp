#include "output/steps_csv.hpp"

#include <fstream>
#include <stdexcept>

namespace linkfem {

StepsCsv::StepsCsv(const std::string& path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot write '" + path + "'");
  std::fprintf(f_, "%s\n", steps_csv_header().c_str());
  std::fflush(f_);
}

StepsCsv::~StepsCsv() {
  if (f_) std::fclose(f_);
}

void StepsCsv::write(const StepResult& r) {
  std::fprintf(f_, "%s\n", steps_csv_row(r).c_str());
  std::fflush(f_);
}

std::vector<StepResult> read_steps_csv(const std::string& path, long last_step) {
  std::vector<StepResult> rows;
  std::ifstream f(path);
  std::string header, line;
  if (!f || !std::getline(f, header)) return rows;
  while (std::getline(f, line)) {
    StepResult r;
    if (!parse_steps_csv_row(header, line, &r) || r.step > last_step) break;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace linkfem
