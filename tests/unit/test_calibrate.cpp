// Calibration: the round trip (calibrate to E, ν; homogenize a packing the
// calibration never saw with the returned k_N, k_S; land within the reported
// scatter), the exact scaling E ∝ k_N of (19)–(20), and clear refusals of
// targets the model cannot reach.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <string>

#include "analysis/calibrate.hpp"
#include "analysis/homogenization.hpp"
#include "analysis/sweep_model.hpp"
#include "model/build_model.hpp"
#include "packing/packing_io.hpp"
#include "util/error.hpp"
#include "petsc_test_main.hpp"

// The sweeps and calibrations here need no zero-energy-mode count (a MUMPS
// factorisation per packing): off for every test of this file.
static const bool kNoModeCount = linkfem::test::for_all_tests(
    [] { PetscOptionsSetValue(nullptr, "-linkfem_count_modes", "false"); });

using namespace linkfem;

namespace {

// Four jammed packings of 100 spheres (seeds 1, 2, 4, 6 of the generator), kept in the tree.
std::string packing(int seed) {
  return std::string(LINKFEM_SOURCE_DIR) + "/tests/regression/calibrate_roundtrip/packing_N100_s" +
         std::to_string(seed) + ".txt";
}

CalibrateOptions options(double E, double nu, double ratio) {
  CalibrateOptions o;
  o.E = E;
  o.nu = nu;
  o.ratio = ratio;
  o.packing_files = {packing(1), packing(2), packing(4)};
  o.seeds = 3;
  o.check_packing = packing(6);
  return o;
}

}  // namespace

TEST(Calibrate, RoundTripLandsWithinTheReportedScatter) {
  const CalibrateOptions o = options(30e9, 0.2, 1.3);
  const CalibrationResult r = calibrate(o, PETSC_COMM_WORLD);
  ASSERT_TRUE(r.reachable) << r.message;
  EXPECT_NEAR(r.nu, 0.2, o.nu_tol);
  EXPECT_NEAR(r.ks / r.kn, r.ksr, 1e-12 * r.ksr);
  EXPECT_GT(r.E_std, 0);
  EXPECT_GT(r.nu_std, 0);
  // (26) inverted gives k_S/k_N = 0.2/1.2 = 0.1667 for ν = 0.2; the numerical root
  // must be near it for I_R = 1.3, where the study finds (26) excellent.
  EXPECT_NEAR(r.ksr, 1.0 / 6.0, 0.05);
  // Fresh packing, returned parameters: within 3 standard deviations of the seeds.
  const Model fresh = build_model(
      elastic_model_input(read_packing(packing(6)), 1.3, r.kn, r.ks, packing(6)), PETSC_COMM_WORLD);
  const HomogenizationResult h = homogenize(fresh);
  EXPECT_NEAR(h.constants.E_avg, 30e9, 3 * r.E_std);
  EXPECT_NEAR(h.constants.nu_avg, 0.2, 3 * r.nu_std + o.nu_tol);
  EXPECT_NEAR(h.constants.E_avg, r.check.E, 1e-9 * 30e9);  // the reported check is this run
  // E/k_N depends on k_S/k_N only (19)–(20): the calibration's own packings, with
  // the returned k_N, k_S, average to the target E (k_N was scaled for exactly that).
  double mean = 0;
  for (int s : {1, 2, 4}) {
    const Model m = build_model(elastic_model_input(read_packing(packing(s)), 1.3, r.kn, r.ks, packing(s)),
                                PETSC_COMM_WORLD);
    mean += homogenize(m).constants.E_avg / 3;
  }
  EXPECT_NEAR(mean, 30e9, 1e-8 * 30e9);
}

TEST(Calibrate, NuAboveTheReachOfTheRatioIsRefusedWithASuggestion) {
  // At I_R = 1.3 these packings reach ν ≈ 0.258 at k_S/k_N = 1e-4; I_R = 1.1 reaches 0.272.
  const CalibrationResult r = calibrate(options(30e9, 0.265, 1.3), PETSC_COMM_WORLD);
  EXPECT_FALSE(r.reachable);
  EXPECT_NE(r.message.find("above what the model reaches"), std::string::npos) << r.message;
  EXPECT_LT(r.nu_max, 0.265);
  ASSERT_TRUE(r.suggested_ratio.has_value()) << r.message;
  EXPECT_DOUBLE_EQ(*r.suggested_ratio, 1.1);
  EXPECT_NE(r.message.find("try --ratio 1.1"), std::string::npos) << r.message;
}

TEST(Calibrate, NuNoRatioReachesSaysSo) {
  const CalibrationResult r = calibrate(options(30e9, 0.45, 1.3), PETSC_COMM_WORLD);
  EXPECT_FALSE(r.reachable);
  EXPECT_FALSE(r.suggested_ratio.has_value());
  EXPECT_NE(r.message.find("no I_R >= 1.05 reaches it"), std::string::npos) << r.message;
}

TEST(Calibrate, NuTooCloseToMinusOneIsBelowTheSearchedRange) {
  CalibrateOptions o = options(1.0, -0.99, 1.3);
  o.ksr_max = 100;  // (26) needs k_S/k_N = (1 + 3.96)/0.01 = 496 for ν = −0.99
  const CalibrationResult r = calibrate(o, PETSC_COMM_WORLD);
  EXPECT_FALSE(r.reachable);
  EXPECT_NE(r.message.find("below what the model reaches"), std::string::npos) << r.message;
  EXPECT_GT(r.nu_min, -0.99);
}

TEST(Calibrate, ImpossibleTargetsAreInputErrors) {
  EXPECT_THROW(calibrate(options(30e9, -1.0, 1.3), PETSC_COMM_WORLD), InputError);
  EXPECT_THROW(calibrate(options(30e9, 0.5, 1.3), PETSC_COMM_WORLD), InputError);
  EXPECT_THROW(calibrate(options(-1.0, 0.2, 1.3), PETSC_COMM_WORLD), InputError);
  // I_R = 5 needs a cell wider than 10 R; these packings have C ≈ 8.7 R.
  EXPECT_THROW(calibrate(options(30e9, 0.2, 5.0), PETSC_COMM_WORLD), InputError);
}

TEST(Calibrate, PowerGeometryTargetNuZeroIsEqualStiffnesses) {
  // With power facets ν = 0 exactly at k_S = k_N, with E = k_N, on any packing
  // (docs/derivations.md, "Power diagram"): the root must land there, and k_N
  // must equal the target E.
  CalibrateOptions o = options(30e9, 0.0, 1.3);
  o.geometry = "power";
  o.nu_tol = 1e-8;
  const CalibrationResult r = calibrate(o, PETSC_COMM_WORLD);
  ASSERT_TRUE(r.reachable) << r.message;
  EXPECT_NEAR(r.ksr, 1.0, 1e-5);
  EXPECT_NEAR(r.kn, 30e9, 1e-5 * 30e9);
  EXPECT_NEAR(r.E_over_kn, 1.0, 1e-6);
  EXPECT_LT(r.E_std, 1e-6 * 30e9);  // no scatter between packings at the exact point
  EXPECT_NEAR(r.check.E, 30e9, 1e-5 * 30e9);
  EXPECT_NEAR(r.check.nu, 0.0, 1e-6);
}

TEST(Calibrate, UnknownGeometryIsAnInputError) {
  CalibrateOptions o = options(30e9, 0.2, 1.3);
  o.geometry = "voronoi";
  EXPECT_THROW(calibrate(o, PETSC_COMM_WORLD), InputError);
}
