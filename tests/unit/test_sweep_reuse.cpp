// Reuse of the homogenization's matrices and solver set-up across k_S/k_N on one
// model (src/analysis/homogenization_operators.hpp): every result equals a
// homogenization of a model built afresh with that material, for the direct
// solver and for GAMG; MUMPS's symbolic factorisation is done once per model;
// a sweep with reuse writes the rows of a sweep without it; a run whose solve
// fails is skipped, not fatal.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "analysis/homogenization.hpp"
#include "analysis/homogenization_operators.hpp"
#include "analysis/sweep.hpp"
#include "analysis/sweep_model.hpp"
#include "analysis/sweep_record.hpp"
#include "model/build_model.hpp"
#include "packing/packing_io.hpp"
#include "petsc_test_main.hpp"
#include "temp_paths.hpp"

// No zero-energy-mode count (a MUMPS factorisation per packing), and PETSc's
// event log on: the tests count symbolic factorisations from it.
static const bool kSetUp = linkfem::test::for_all_tests([] {
  PetscLogDefaultBegin();
  PetscOptionsSetValue(nullptr, "-linkfem_count_modes", "false");
});

using namespace linkfem;

namespace {

const std::string kPacking = std::string(LINKFEM_TEST_DATA) + "/yade_N100_s1.txt";
// ν ≈ 0 near k_S/k_N = 1 (26): values away from it keep a relative check of ν meaningful.
const std::vector<double> kRatios = {0.05, 30.0, 0.3, 3.0};

/// Sets a PETSc option for the life of the object.
struct ScopedOption {
  std::string name;
  ScopedOption(const std::string& n, const std::string& v) : name(n) {
    PetscOptionsSetValue(nullptr, n.c_str(), v.c_str());
  }
  ~ScopedOption() { PetscOptionsClearValue(nullptr, name.c_str()); }
};

void expect_same(const HomogenizationResult& a, const HomogenizationResult& b, const std::string& what,
                 double tol) {
  const double scale = b.D.cwiseAbs().maxCoeff();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(a.D(i, j), b.D(i, j), tol * scale) << what << " D" << i + 1 << j + 1;
  EXPECT_NEAR(a.constants.E_avg, b.constants.E_avg, tol * std::abs(b.constants.E_avg)) << what;
  EXPECT_NEAR(a.constants.nu_avg, b.constants.nu_avg, tol * std::abs(b.constants.nu_avg)) << what;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.constants.E[i], b.constants.E[i], tol * std::abs(b.constants.E[i])) << what;
    EXPECT_NEAR(a.constants.G[i], b.constants.G[i], tol * std::abs(b.constants.G[i])) << what;
  }
  EXPECT_EQ(a.matrix_mallocs, 0) << what;
}

/// One model, one set of operators, the materials of kRatios in turn; each
/// result against a fresh model + homogenize().
void check_reuse_against_fresh(double ratio, const std::string& solver, double tol = 1e-10) {
  const Packing p = read_packing(kPacking);
  Model m = build_model(elastic_model_input(p, ratio, 2.0, 2.0 * kRatios[0], kPacking), PETSC_COMM_WORLD);
  HomogenizationOperators ops(m, true);
  for (double a : kRatios) {
    set_elastic_links(m, 2.0, 2.0 * a);
    const HomogenizationResult reused = homogenize(m, ops);
    EXPECT_NE(reused.solver.find(solver), std::string::npos) << reused.solver;
    const Model fresh_model =
        build_model(elastic_model_input(p, ratio, 2.0, 2.0 * a, kPacking), PETSC_COMM_WORLD);
    const HomogenizationResult fresh = homogenize(fresh_model);
    expect_same(reused, fresh, solver + " k_S/k_N=" + std::to_string(a), tol);
    // The affine bound and (26)–(27) follow the material too.
    EXPECT_NEAR(reused.analytic.nu, (1 - a) / (4 + a), 1e-14);
    EXPECT_NEAR(reused.D_affine(0, 0), fresh.D_affine(0, 0), 1e-12 * fresh.D_affine(0, 0));
  }
  EXPECT_EQ(ops.setups(), int(kRatios.size()));
}

/// Times the PETSc event `name` has run so far (logging is on, see main()).
int event_count(const char* name) {
  PetscLogEvent e;
  PetscLogEventGetId(name, &e);
  PetscEventPerfInfo info;
  PetscLogEventGetPerfInfo(0, e, &info);
  return info.count;
}

std::vector<std::vector<std::string>> csv_rows(const std::string& path, std::vector<std::string>& header) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  header = split_csv_line(line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) rows.push_back(split_csv_line(line));
  return rows;
}

}  // namespace

TEST(SweepReuse, DirectSolverGivesTheResultsOfAFreshSetUp) {
  check_reuse_against_fresh(1.3, "cholesky");
}

TEST(SweepReuse, GamgGivesTheResultsOfAFreshSetUp) {
  ScopedOption gamg("-pc_type", "gamg");
  check_reuse_against_fresh(1.05, "gamg");
}

// Kept prolongators (asked for): another preconditioner, so CG stops elsewhere
// within its tolerance (rtol 1e-12 on the true residual). Measured here:
// ≈ 2e-10 relative at k_S/k_N = 30 with prolongators from k_S/k_N = 0.05; 1e-8
// bounds it with room and still fails for a wrong operator.
TEST(SweepReuse, GamgWithKeptProlongatorsStaysWithinTheSolverTolerance) {
  ScopedOption gamg("-pc_type", "gamg"), keep("-pc_gamg_reuse_interpolation", "true");
  check_reuse_against_fresh(1.05, "gamg", 1e-8);
}

TEST(SweepReuse, TheSymbolicFactorisationIsDoneOncePerModel) {
  const Packing p = read_packing(kPacking);
  for (const bool reuse : {true, false}) {
    Model m = build_model(elastic_model_input(p, 1.3, 1.0, 0.1, kPacking), PETSC_COMM_WORLD);
    HomogenizationOperators ops(m, reuse);
    const int sym0 = event_count("MatCholFctrSym"), num0 = event_count("MatCholFctrNum");
    for (double a : {0.1, 1.0, 10.0}) {
      set_elastic_links(m, 1.0, a);
      homogenize(m, ops);
    }
    EXPECT_EQ(event_count("MatCholFctrNum") - num0, 3) << "reuse " << reuse;
    EXPECT_EQ(event_count("MatCholFctrSym") - sym0, reuse ? 1 : 3) << "reuse " << reuse;
  }
}

TEST(SweepReuse, ASweepWithReuseWritesTheRowsOfASweepWithout) {
  const auto dir = linkfem::test::temp_path("linkfem_test_sweep_reuse");
  std::filesystem::remove_all(dir);
  SweepOptions o;
  o.packing_files = {kPacking};
  o.ratios = {1.05, 1.3};
  o.ksr = {0.01, 0.25, 4.0};
  o.kn = 3.0;
  std::vector<std::vector<std::string>> rows[2];
  std::vector<std::string> header;
  for (int reuse = 0; reuse < 2; ++reuse) {
    o.reuse = reuse == 1;
    o.csv = (dir / ("s" + std::to_string(reuse) + ".csv")).string();
    ASSERT_EQ(run_sweep(o, PETSC_COMM_WORLD).done, 6);
    rows[reuse] = csv_rows(o.csv, header);
  }
  ASSERT_EQ(rows[0].size(), 6u);
  ASSERT_EQ(rows[1].size(), 6u);
  auto column = [&](const std::string& name) {
    return size_t(std::find(header.begin(), header.end(), name) - header.begin());
  };
  for (size_t r = 0; r < 6; ++r)
    for (size_t c = 0; c < header.size(); ++c) {
      const std::string& h = header[c];
      // Wall times differ; the iteration counts may (the solver's path, not its answer).
      if (h.rfind("t_", 0) == 0 || h.rfind("iterations", 0) == 0) continue;
      const std::string &a = rows[0][r][c], &b = rows[1][r][c];
      if (h == "packing" || h == "solver") {
        EXPECT_EQ(a, b) << h;
        continue;
      }
      const double x = std::stod(a), y = std::stod(b);
      // A matrix entry relative to its matrix' largest entry, the rest relative to themselves.
      double scale = std::abs(x);
      for (const std::string m : {"D", "C", "affine_D", "love_weber_D"})
        if (h.size() == m.size() + 2 && h.compare(0, m.size(), m) == 0 && std::isdigit(h[m.size()])) {
          scale = 0;
          for (int i = 1; i <= 6; ++i)
            for (int j = 1; j <= 6; ++j)
              scale =
                  std::max(scale, std::abs(std::stod(rows[0][r][column(m + std::to_string(10 * i + j))])));
        }
      EXPECT_NEAR(x, y, 1e-10 * scale) << "row " << r << " column " << h;
    }
}

TEST(SweepReuse, ARunWhoseSolveFailsCostsItsRowNotTheSweep) {
  const auto dir = linkfem::test::temp_path("linkfem_test_sweep_fail");
  std::filesystem::remove_all(dir);
  SweepOptions o;
  o.packing_files = {kPacking};
  o.ratios = {1.3};
  o.ksr = {0.1, 1.0};
  o.csv = (dir / "s.csv").string();
  std::vector<std::string> said;
  o.notice = [&](const std::string& s) { said.push_back(s); };
  {
    // Two unpreconditioned CG iterations cannot reach rtol 1e-12.
    ScopedOption none("-pc_type", "none"), few("-ksp_max_it", "2");
    const SweepSummary s = run_sweep(o, PETSC_COMM_WORLD);
    EXPECT_EQ(s.done, 0);
    EXPECT_EQ(s.skipped, 2);
  }
  ASSERT_FALSE(said.empty());
  EXPECT_NE(said.front().find("skipped N=100 seed=1 I_R=1.3 k_S/k_N=0.1: "), std::string::npos)
      << said.front();
  EXPECT_NE(said.front().find("did not converge"), std::string::npos) << said.front();
  // Nothing was written for them: a re-run with a working solver computes both.
  const SweepSummary again = run_sweep(o, PETSC_COMM_WORLD);
  EXPECT_EQ(again.done, 2);
  EXPECT_EQ(again.resumed, 0);
}
