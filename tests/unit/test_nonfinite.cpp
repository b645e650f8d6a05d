// NaN and inf stop a step or a load case with a message naming where they came
// from (issue "bad numerics"). A test-only link material, registered here with
// the same one line as the built-in ones, is linear elastic until |ε| reaches a
// limit and returns a NaN stress (optionally a NaN tangent) beyond it. On the
// 3×3×3 simple cubic cell every x-link carries ε_N = E_xx exactly (D_e is
// diagonal, so uniaxial tension has no lateral strain), which tells by hand
// which links must be named and at which strain the run must stop.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "analysis/homogenization.hpp"
#include "analysis/kinematic_homogenization.hpp"
#include "cell_fixtures.hpp"
#include "fem/nonfinite.hpp"
#include "model/build_model.hpp"
#include "petsc_test_main.hpp"
#include "registry/analysis_registry.hpp"
#include "registry/material_registry.hpp"
#include "temp_paths.hpp"

namespace linkfem {

/// Test only: σ = diag(k_N, k_S, k_S) ε while |ε| < eps_nan, NaN beyond; with
/// tangent_nan 1 the tangent is NaN there too.
class TestLinkNanAbove : public LinkMaterial {
 public:
  explicit TestLinkNanAbove(const ParamValues& p)
      : kn_(p.real("kn")), ks_(p.real("ks")), limit_(p.real("eps_nan")), nan_tangent_(p.integer("tangent_nan") != 0) {}
  TestLinkNanAbove(double kn, double ks, double limit, bool nan_tangent)
      : kn_(kn), ks_(ks), limit_(limit), nan_tangent_(nan_tangent) {}
  static ParamSpec params() {
    ParamSpec s;
    s.real("kn", "normal stiffness").required().positive();
    s.real("ks", "shear stiffness").required().min(0.0);
    s.real("eps_nan", "from this |strain| on the stress is NaN").required().min(0.0);
    s.integer("tangent_nan", "1: the tangent is NaN there too").min(0).max(1).value(0);
    return s;
  }
  bool evaluate(const Vec3& eps, const double*, double*, const LinkInfo&, TangentKind, Vec3& sigma,
                Mat3& tangent) const override {
    tangent = elastic_stiffness();
    sigma = tangent * eps;
    if (eps.norm() >= limit_) {
      sigma.setConstant(std::numeric_limits<double>::quiet_NaN());
      if (nan_tangent_) tangent.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    return true;
  }
  Mat3 elastic_stiffness() const override { return Vec3(kn_, ks_, ks_).asDiagonal(); }
  bool is_linear() const override { return true; }

 private:
  double kn_, ks_, limit_;
  bool nan_tangent_;
};

LINKFEM_REGISTER_MATERIAL(TestLinkNanAbove, "TestLinkNanAbove");

namespace {

namespace fs = std::filesystem;

constexpr int kCell = 3;  // particles per edge: input index = 9 i + 3 j + k, x = (2 i + 1) R

ModelInput homogenization_input(double limit, bool nan_tangent) {
  ModelInput in = test::make_input(test::simple_cubic(kCell, 1.0), 1.05, 1.0, 0.5);
  in.materials[1] = {1, "TestLinkNanAbove", std::make_shared<TestLinkNanAbove>(1.0, 0.5, limit, nan_tangent), {}};
  return in;
}

/// The two particles a message names as "particles A–B".
std::pair<long, long> named_particles(const std::string& text) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("particles ([0-9]+)–([0-9]+)"))) return {-1, -1};
  return {std::stol(m[1]), std::stol(m[2])};
}

/// Input particles a, b of the simple cubic cell are neighbours along x.
bool x_neighbours(long a, long b) {
  const long di = std::abs(a / 9 - b / 9);
  return a >= 0 && b >= 0 && a % 9 == b % 9 && (di == 1 || di == kCell - 1);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(NonFinite, FindsTheLowestBadRowOnEveryRank) {
  PetscVec v;
  VecCreateMPI(PETSC_COMM_WORLD, PETSC_DECIDE, 40, v.out());
  VecSet(v, 1.0);
  VecAssemblyBegin(v);
  VecAssemblyEnd(v);
  EXPECT_FALSE(find_nonfinite(v).found());
  VecSetValue(v, 31, -std::numeric_limits<double>::infinity(), INSERT_VALUES);
  VecSetValue(v, 17, std::numeric_limits<double>::quiet_NaN(), INSERT_VALUES);
  VecAssemblyBegin(v);
  VecAssemblyEnd(v);
  const NonFiniteEntry e = find_nonfinite(v);
  EXPECT_EQ(e.row, 17);
  EXPECT_TRUE(std::isnan(e.value));
  VecSetValue(v, 17, 2.0, INSERT_VALUES);
  VecAssemblyBegin(v);
  VecAssemblyEnd(v);
  const NonFiniteEntry f = find_nonfinite(v);
  EXPECT_EQ(f.row, 31);
  EXPECT_EQ(value_word(f.value), "-inf");
}

TEST(NonFinite, DofWords) {
  Model m;
  m.n_particle_nodes = 2;
  m.control_node = 2;
  m.node_begin = {0, 3};  // one rank owns both particles and the control node
  m.local_particle = {7, 3};
  EXPECT_EQ(dof_description(m, 6 + 4, DofMeaning::Displacement), "particle 3, φy");
  EXPECT_EQ(dof_description(m, 2, DofMeaning::Force), "particle 7, force f_z");
  EXPECT_EQ(dof_description(m, 12 + 5, DofMeaning::Displacement), "macroscopic strain ε_xy");
  EXPECT_EQ(dof_description(m, 12 + 3, DofMeaning::Force), "macroscopic stress × V, σ_yz");
}

// Unit strains stretch the x-links to ε_N = 1 in load case 1: their stress is
// NaN, the reactions (K at u = 0 times x) are not; the Love–Weber stress names
// an x-link.
TEST(NonFinite, HomogenizationNamesLoadCaseAndLink) {
  const Model m = build_model(homogenization_input(0.5, false), PETSC_COMM_WORLD);
  const std::string e = error_of([&] { homogenize(m); });
  EXPECT_NE(e.find("load case 1 (ε_xx = 1)"), std::string::npos) << e;
  EXPECT_NE(e.find("link stress is not finite"), std::string::npos) << e;
  EXPECT_NE(e.find("stress (nan, nan, nan)"), std::string::npos) << e;
  const auto [a, b] = named_particles(e);
  EXPECT_TRUE(x_neighbours(a, b)) << e;
}

TEST(NonFinite, HomogenizationRefusesNonFiniteStiffness) {
  const Model m = build_model(homogenization_input(0.0, true), PETSC_COMM_WORLD);
  const std::string e = error_of([&] { homogenize(m); });
  EXPECT_NE(e.find("homogenization: the stiffness matrix holds nan in the row of particle "), std::string::npos) << e;
}

TEST(NonFinite, KinematicHomogenizationNamesLoadCaseAndLink) {
  const Model m = build_model(homogenization_input(0.5, false), PETSC_COMM_WORLD);
  const std::string e = error_of([&] { homogenize_kinematic(m, 2.1); });
  EXPECT_NE(e.find("kinematic homogenization: load case 1 (ε_xx = 1)"), std::string::npos) << e;
  const auto [a, b] = named_particles(e);
  EXPECT_TRUE(x_neighbours(a, b)) << e;
}

struct RunOutput {
  int code = 0;
  std::string out, err;
};

/// Run a deck's analysis as `linkfem DECK -o DIR` does, capturing what it prints.
RunOutput run_deck_text(const std::string& deck, const fs::path& dir) {
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  const ModelInput in =
      test::model_input_from_text(deck, {{"p.txt", test::packing_text(test::simple_cubic(kCell, 1.0))}});
  auto runner = AnalysisRegistry::instance().find(in.analysis)->prepare(in);
  Model model = build_model(in, PETSC_COMM_WORLD);
  RunContext ctx{model, in, dir.string(), rank == 0, {}, {}};
  RunOutput r;
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  r.code = runner->run(ctx);
  r.out = testing::internal::GetCapturedStdout();
  r.err = testing::internal::GetCapturedStderr();
  return r;
}

std::vector<std::vector<double>> csv_rows(const fs::path& p) {
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(f, line)) {
    std::vector<double> row;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) row.push_back(std::atof(cell.c_str()));
    rows.push_back(row);
  }
  return rows;
}

// Uniaxial tension in steps Δ = 1e-4; the stress turns NaN at |ε| = 3.3e-4.
// The predictor moves only E_xx, so the links through the x faces see
// E_c + (C/L) f Δ = E_c + 3 f Δ (f: the step as a fraction of Δ) before Newton
// spreads it: every attempt whose predictor passes the limit is cut, and at the
// minimum step f = 1/16 the run gives up with t − 3Δ/16 < E_last < t.
TEST(NonFinite, QuasistaticCutsThenStopsNamingStepAndLink) {
  const double limit = 3.3e-4, delta = 1e-4, fmin = 1.0 / 16;
  const fs::path dir = linkfem::test::temp_path("linkfem_test_nonfinite_qs");
  const RunOutput r = run_deck_text(
      "Analysis quasistatic min_step 0.0625 vtk_every -1 checkpoint_every 1\n"
      "Packing file \"p.txt\"\n"
      "Links ratio 1.05 material 1\n"
      "Material 1 TestLinkNanAbove kn 1.0 ks 0.5 eps_nan 3.3e-4\n"
      "Load uniaxial direction 1 0 0 strain 1e-3 steps 10\n",
      dir);
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  EXPECT_EQ(r.code, 4);  // the driver's "step too small" exit status
  if (rank != 0) return;
  const auto rows = csv_rows(dir / "steps.csv");
  ASSERT_GE(rows.size(), 3u) << r.out << r.err;
  // The rows are genuine committed steps: 1, 2, …; E_load below the limit and
  // rising; S = π k_N / 4 · E (the closed form of the cell).
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][0], double(i + 1));
    EXPECT_LT(rows[i][14], limit);
    if (i) {
      EXPECT_GT(rows[i][14], rows[i - 1][14]);
    }
    EXPECT_NEAR(rows[i][15], M_PI / 4 * rows[i][14], 1e-9 * limit);
  }
  EXPECT_GT(rows.back()[14], limit - 3 * fmin * delta);
  const std::string next = "step " + std::to_string(rows.size() + 1);
  // Each rejected attempt is printed with the reason in words and the quantity.
  EXPECT_NE(r.out.find("cut: " + next + " rejected (DIVERGED_FUNCTION_DOMAIN after 0 Newton iterations: the "
                       "residual is not finite: link stress of link "),
            std::string::npos)
      << r.out;
  // The final error names the step, the quantity and the link (an x-link).
  const std::string giving_up = "giving up: " + next + " of load segment 1 (line 5) did not converge "
                                "(DIVERGED_FUNCTION_DOMAIN after 0 Newton iterations: the residual is not finite: "
                                "link stress of link ";
  const size_t at = r.err.find(giving_up);
  ASSERT_NE(at, std::string::npos) << r.err;
  const auto [a, b] = named_particles(r.err.substr(at));
  EXPECT_TRUE(x_neighbours(a, b)) << r.err;
  EXPECT_NE(r.err.find("stress (nan, nan, nan)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the " + std::to_string(rows.size()) + " steps done are in"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "checkpoint.h5"));
}

}  // namespace
}  // namespace linkfem
