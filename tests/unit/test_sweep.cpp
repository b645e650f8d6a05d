// The micro–macro sweep: one CSV row per combination, equal to a single
// homogenization of the same model built afresh; resume skips rows already
// written; impossible combinations are skipped with a reason.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "analysis/homogenization.hpp"
#include "analysis/sweep.hpp"
#include "analysis/sweep_model.hpp"
#include "analysis/sweep_record.hpp"
#include "model/build_model.hpp"
#include "packing/packing_io.hpp"
#include "petsc_test_main.hpp"
#include "temp_paths.hpp"

// The sweeps and calibrations here need no zero-energy-mode count (a MUMPS
// factorisation per packing): off for every test of this file.
static const bool kNoModeCount = linkfem::test::for_all_tests(
    [] { PetscOptionsSetValue(nullptr, "-linkfem_count_modes", "false"); });

using namespace linkfem;

namespace {

const std::string kPacking = std::string(LINKFEM_TEST_DATA) + "/yade_N100_s1.txt";

std::filesystem::path scratch(const std::string& name) {
  auto d = linkfem::test::temp_path("linkfem_test_sweep_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  const auto header = split_csv_line(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const auto cells = split_csv_line(line);
    EXPECT_EQ(cells.size(), header.size()) << line;
    std::map<std::string, std::string> r;
    for (size_t k = 0; k < header.size() && k < cells.size(); ++k) r[header[k]] = cells[k];
    rows.push_back(r);
  }
  return rows;
}

double num(const std::map<std::string, std::string>& row, const std::string& col) {
  auto it = row.find(col);
  EXPECT_NE(it, row.end()) << col;
  return it == row.end() ? NAN : std::stod(it->second);
}

SweepOptions file_sweep(const std::string& csv) {
  SweepOptions o;
  o.packing_files = {kPacking};
  o.ratios = {1.05, 1.3};
  o.ksr = {0.1, 1.0};
  o.kn = 2.5;
  o.csv = csv;
  return o;
}

}  // namespace

TEST(Sweep, OneRowPerCombinationEqualToASingleFreshRun) {
  const auto dir = scratch("rows");
  const std::string csv = (dir / "s.csv").string();
  const SweepSummary s = run_sweep(file_sweep(csv), PETSC_COMM_WORLD);
  EXPECT_EQ(s.total, 4);
  EXPECT_EQ(s.done, 4);
  EXPECT_EQ(s.skipped, 0);
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 4u);
  const Packing p = read_packing(kPacking);
  int k = 0;
  for (double ratio : {1.05, 1.3})
    for (double a : {0.1, 1.0}) {
      const auto& row = rows[size_t(k++)];
      EXPECT_DOUBLE_EQ(num(row, "ratio"), ratio);
      EXPECT_DOUBLE_EQ(num(row, "ksr"), a);
      EXPECT_DOUBLE_EQ(num(row, "ks"), 2.5 * a);
      // A model built from scratch with this material (no swapping) and one homogenization.
      const Model m = build_model(elastic_model_input(p, ratio, 2.5, 2.5 * a, kPacking), PETSC_COMM_WORLD);
      const HomogenizationResult r = homogenize(m);
      const double tol = 1e-10 * std::abs(r.constants.E_avg);
      EXPECT_NEAR(num(row, "E_avg"), r.constants.E_avg, tol);
      EXPECT_NEAR(num(row, "nu_avg"), r.constants.nu_avg, 1e-10);
      EXPECT_NEAR(num(row, "dE"), r.constants.anisotropy.dE, 1e-9);
      EXPECT_NEAR(num(row, "dnu"), r.constants.anisotropy.dnu, 1e-9);
      EXPECT_NEAR(num(row, "dG"), r.constants.anisotropy.dG, 1e-9);
      EXPECT_NEAR(num(row, "delta"), r.constants.anisotropy.delta, 1e-9);
      EXPECT_NEAR(num(row, "E2"), r.constants.E[1], tol);
      EXPECT_NEAR(num(row, "nu31"), r.constants.nu(2, 0), 1e-10);
      EXPECT_NEAR(num(row, "G12"), r.constants.G[2], tol);
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
          const std::string ij = std::to_string(i + 1) + std::to_string(j + 1);
          EXPECT_NEAR(num(row, "D" + ij), r.D(i, j), tol) << ij;
          EXPECT_NEAR(num(row, "affine_D" + ij), r.D_affine(i, j), tol) << ij;
        }
      EXPECT_EQ(num(row, "n_links"), double(m.stats.n_links));
      EXPECT_EQ(num(row, "n_rattlers"), double(m.stats.n_rattlers));
      EXPECT_NEAR(num(row, "packing_fraction"), p.packing_fraction(), 1e-14);
      // (26)–(27) by hand from the row's own Σ A L / V: an independent check of the analytic columns.
      const double sal = num(row, "sum_area_length_over_volume");
      EXPECT_NEAR(num(row, "analytic_nu"), (1 - a) / (4 + a), 1e-14);
      EXPECT_NEAR(num(row, "analytic_E"), 2.5 * sal / 3 * (2 + 3 * a) / (4 + a), 1e-12 * sal);
      // Σ A L / V = π R² Σ L / V for equal radii R = 1 (1).
      EXPECT_NEAR(sal, M_PI * num(row, "sum_link_length_over_volume"), 1e-12 * sal);
    }
}

TEST(Sweep, ResumeSkipsRowsAlreadyWrittenAndDropsAHalfLine) {
  const auto dir = scratch("resume");
  const std::string csv = (dir / "s.csv").string();
  SweepOptions o = file_sweep(csv);
  o.ratios = {1.3};
  o.ksr = {0.1};
  ASSERT_EQ(run_sweep(o, PETSC_COMM_WORLD).done, 1);
  const auto first = read_csv(csv);
  // A run killed while writing a row leaves a line without its newline.
  { std::ofstream(csv, std::ios::app) << "100,1,1.3,0.5,2.5,1.2"; }
  o.ksr = {0.1, 0.5, 1.0};
  const SweepSummary s = run_sweep(o, PETSC_COMM_WORLD);
  EXPECT_EQ(s.resumed, 1);
  EXPECT_EQ(s.done, 2);
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0], first[0]);
  EXPECT_DOUBLE_EQ(num(rows[1], "ksr"), 0.5);
  EXPECT_DOUBLE_EQ(num(rows[2], "ksr"), 1.0);
  // The same arguments again: nothing to do.
  const SweepSummary again = run_sweep(o, PETSC_COMM_WORLD);
  EXPECT_EQ(again.done, 0);
  EXPECT_EQ(again.resumed, 3);
  EXPECT_EQ(read_csv(csv).size(), 3u);
}

TEST(Sweep, RefusesToAppendToACsvWithOtherColumns) {
  const auto dir = scratch("header");
  const std::string csv = (dir / "s.csv").string();
  { std::ofstream(csv) << "a,b,c\n1,2,3\n"; }
  EXPECT_THROW(run_sweep(file_sweep(csv), PETSC_COMM_WORLD), InputError);
}

TEST(Sweep, CellTooSmallForTheInteractionRatioIsSkippedWithAReason) {
  const auto dir = scratch("skip");
  SweepOptions o = file_sweep((dir / "s.csv").string());
  o.ratios = {5.0};  // 2 * 5 * R = 10 > C = 8.72
  std::vector<std::string> said;
  o.notice = [&](const std::string& s) { said.push_back(s); };
  const SweepSummary s = run_sweep(o, PETSC_COMM_WORLD);
  EXPECT_EQ(s.skipped, 2);
  EXPECT_EQ(s.done, 0);
  ASSERT_FALSE(said.empty());
  EXPECT_NE(said.front().find("skipped"), std::string::npos) << said.front();
  EXPECT_NE(said.front().find("use N >"), std::string::npos) << said.front();
  // N_needed = 100 (10 / 8.7229)^3 = 150.7 → "use N > 151"
  EXPECT_NE(said.front().find("151"), std::string::npos) << said.front();
}

TEST(Sweep, GeneratedPackingsAreCachedAndReused) {
  const auto dir = scratch("cache");
  SweepOptions o;
  o.n = {100};
  o.seeds = {1};
  o.ratios = {1.3};
  o.ksr = {0.5};
  o.csv = (dir / "s.csv").string();
  o.cache_dir = (dir / "packings").string();
  o.threads = 1;
  ASSERT_EQ(run_sweep(o, PETSC_COMM_WORLD).done, 1);
  const std::string cached = cached_packing_path(o.cache_dir, 100, 1, 1.0);
  ASSERT_TRUE(std::filesystem::exists(cached));
  const Packing p = read_packing(cached);
  EXPECT_EQ(p.size(), 100u);
  const auto rows = read_csv(o.csv);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].at("n"), "100");
  EXPECT_NEAR(num(rows[0], "packing_fraction"), p.packing_fraction(), 1e-14);
}
