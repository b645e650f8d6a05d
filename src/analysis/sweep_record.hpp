#pragma once
/// One row of the sweep CSV: the run's key (N, seed, I_R, k_S/k_N, k_N) and every
/// field of homogenization.json (src/output/homogenization_report.cpp), flattened
/// (matrices as D11 … D66, row-major; timings by phase, seconds).
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/homogenization.hpp"
#include "model/model.hpp"

namespace linkfem {

struct SweepKey {
  std::int64_t n = 0;      ///< particles in the packing
  std::uint64_t seed = 0;  ///< generator seed (or 1-based index of a packing file)
  double ratio = 1;        ///< interaction ratio I_R
  double ksr = 1;          ///< k_S / k_N
  double kn = 1;           ///< k_N (stress units)
  bool operator==(const SweepKey&) const = default;
};

/// Column names, in order.
std::vector<std::string> sweep_csv_header();

/// The row of one run; numbers with 17 significant digits (the JSON's precision).
std::vector<std::string> sweep_csv_row(const SweepKey& key, const std::string& packing, const Model& m,
                                       const HomogenizationResult& r);

/// Split a CSV line (no quoting: none of our fields holds a comma).
std::vector<std::string> split_csv_line(const std::string& line);

/// Read the key of a row written by sweep_csv_row.
SweepKey sweep_key_of_row(const std::vector<std::string>& header, const std::vector<std::string>& row);

}  // namespace linkfem
