#include "analysis/sweep_record.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "output/json.hpp"

namespace linkfem {

namespace {

/// Timing phases written as columns (homogenize() and the sweep's own set-up).
const char* const kTimingPhases[] = {"packing", "model_setup", "assembly", "solver_setup",
                                     "solve", "stress_recovery", "mode_count"};

void matrix_names(std::vector<std::string>& h, const std::string& prefix) {
  for (int i = 1; i <= 6; ++i)
    for (int j = 1; j <= 6; ++j) h.push_back(prefix + std::to_string(i) + std::to_string(j));
}

void matrix_values(std::vector<std::string>& v, const Mat6& m) {
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) v.push_back(json_number(m(i, j)));
}

}  // namespace

std::vector<std::string> sweep_csv_header() {
  std::vector<std::string> h = {"n", "seed", "ratio", "ksr", "kn", "ks", "packing",
                                "E_avg", "nu_avg", "G_t", "dE", "dnu", "dG", "delta",
                                "analytic_E", "analytic_nu", "E1", "E2", "E3",
                                "nu12", "nu13", "nu21", "nu23", "nu31", "nu32", "G23", "G31", "G12",
                                "n_particles", "n_input_particles", "n_links", "n_periodic_links",
                                "n_rattlers", "n_links_removed", "n_two_link_particles", "zero_energy_modes",
                                "packing_fraction", "volume", "sum_link_length_over_volume",
                                "sum_area_length_over_volume", "solver"};
  for (int k = 1; k <= 6; ++k) h.push_back("iterations" + std::to_string(k));
  matrix_names(h, "D");
  matrix_names(h, "C");
  matrix_names(h, "affine_D");
  matrix_names(h, "love_weber_D");
  for (const char* p : kTimingPhases) h.push_back(std::string("t_") + p);
  return h;
}

std::vector<std::string> sweep_csv_row(const SweepKey& key, const std::string& packing, const Model& m,
                                       const HomogenizationResult& r) {
  const auto& c = r.constants;
  const auto& s = m.stats;
  auto num = [](double x) { return json_number(x); };
  auto count = [](long x) { return std::to_string(x); };
  std::string solver = r.solver;
  std::replace(solver.begin(), solver.end(), ',', ';');
  std::vector<std::string> v = {count(long(key.n)), std::to_string(key.seed), num(key.ratio), num(key.ksr),
                                num(key.kn), num(key.kn * key.ksr), packing,
                                num(c.E_avg), num(c.nu_avg), num(c.G_t), num(c.anisotropy.dE),
                                num(c.anisotropy.dnu), num(c.anisotropy.dG), num(c.anisotropy.delta),
                                num(r.analytic.E), num(r.analytic.nu), num(c.E[0]), num(c.E[1]), num(c.E[2]),
                                num(c.nu(0, 1)), num(c.nu(0, 2)), num(c.nu(1, 0)), num(c.nu(1, 2)),
                                num(c.nu(2, 0)), num(c.nu(2, 1)), num(c.G[0]), num(c.G[1]), num(c.G[2]),
                                count(long(s.n_particles)), count(long(s.n_input_particles)),
                                count(long(s.n_links)), count(long(s.n_periodic_links)),
                                count(long(s.n_rattlers)), count(long(s.n_links_removed)),
                                count(long(s.n_two_link)), count(r.zero_energy_modes),
                                num(s.packing_fraction), num(m.volume), num(s.sum_link_length / m.volume),
                                num(r.sum_area_length / m.volume), solver};
  for (int k = 0; k < 6; ++k) v.push_back(count(r.iterations[k]));
  matrix_values(v, r.D);
  matrix_values(v, c.C);
  matrix_values(v, r.D_affine);
  matrix_values(v, r.D_love_weber);
  for (const char* p : kTimingPhases) {
    auto it = r.timings.find(p);
    v.push_back(num(it == r.timings.end() ? 0.0 : it->second));
  }
  return v;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

SweepKey sweep_key_of_row(const std::vector<std::string>& header, const std::vector<std::string>& row) {
  auto field = [&](const char* name) -> const std::string& {
    const auto it = std::find(header.begin(), header.end(), name);
    const size_t k = size_t(it - header.begin());
    if (it == header.end() || k >= row.size()) throw std::runtime_error(std::string("no column ") + name);
    return row[k];
  };
  SweepKey key;
  key.n = std::strtoll(field("n").c_str(), nullptr, 10);
  key.seed = std::strtoull(field("seed").c_str(), nullptr, 10);
  key.ratio = std::strtod(field("ratio").c_str(), nullptr);
  key.ksr = std::strtod(field("ksr").c_str(), nullptr);
  key.kn = std::strtod(field("kn").c_str(), nullptr);
  return key;
}

}  // namespace linkfem
