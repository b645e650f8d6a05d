// Load frames of the quasi-static analysis: the Voigt strain rotation R against
// hand-computed cases, the stress transform Rᵀ against the tensor rotation, and
// the Load record validation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/load_frame.hpp"
#include "analysis/quasistatic_load.hpp"

using namespace linkfem;

namespace {

Mat3 rot_z(double a) {
  Mat3 Q;  // rows: the frame axes
  Q << std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1;
  return Q;
}

Vec6 stress_voigt(const Mat3& s) {
  Vec6 v;
  v << s(0, 0), s(1, 1), s(2, 2), s(1, 2), s(2, 0), s(0, 1);
  return v;
}

std::vector<Record> records(const std::string& text) { return tokenize_deck(text, "t.in"); }

}  // namespace

TEST(LoadFrame, IdentityFrameGivesIdentity) {
  EXPECT_LT((voigt_strain_rotation(Mat3::Identity()) - Mat6::Identity()).norm(), 1e-15);
}

TEST(LoadFrame, UniaxialStrainRotatedAboutZ) {
  // ε' = e1'⊗e1' with e1' = (c, s, 0): E = (c², s², 0, 0, 0, 2cs) by hand.
  const double a = 0.3, c = std::cos(a), s = std::sin(a);
  const Vec6 E = voigt_strain_rotation(rot_z(a)) * Vec6::Unit(0);
  Vec6 ref;
  ref << c * c, s * s, 0, 0, 0, 2 * c * s;
  EXPECT_LT((E - ref).norm(), 1e-15);
}

TEST(LoadFrame, ShearAt45DegreesIsPureStretch) {
  // d = (1,1)/√2, n = (−1,1)/√2: γ'_12 = 1 gives ε = ½ diag(−1, 1, 0) (by hand).
  const Mat3 Q = frame_from_shear(Vec3(-1, 1, 0), Vec3(1, 1, 0));
  const Vec6 E = voigt_strain_rotation(Q) * Vec6::Unit(5);
  Vec6 ref;
  ref << -0.5, 0.5, 0, 0, 0, 0;
  EXPECT_LT((E - ref).norm(), 1e-15);
  EXPECT_NEAR(Q.determinant(), 1.0, 1e-15);
}

TEST(LoadFrame, StressTransformIsTensorRotation) {
  // S' = Rᵀ S must equal the Voigt form of Q σ Qᵀ for any symmetric σ.
  const Mat3 Q = frame_from_axis(Vec3(0.3, -0.7, 0.5));
  Mat3 s;
  s << 1.0, 0.2, -0.4, 0.2, -2.0, 0.7, -0.4, 0.7, 0.5;
  const Vec6 lhs = voigt_strain_rotation(Q).transpose() * stress_voigt(s);
  EXPECT_LT((lhs - stress_voigt(Q * s * Q.transpose())).norm(), 1e-14);
}

TEST(LoadFrame, AxisFrameIsOrthonormalWithFirstAxisD) {
  const Vec3 d(0.866, 0.5, 0);
  const Mat3 Q = frame_from_axis(d);
  EXPECT_LT((Q * Q.transpose() - Mat3::Identity()).norm(), 1e-15);
  EXPECT_NEAR(Q.determinant(), 1.0, 1e-15);
  EXPECT_LT((Q.row(0).transpose() - d.normalized()).norm(), 1e-15);
}

TEST(LoadFrame, AnglesGiveTheDirection) {
  EXPECT_LT((direction_from_angles(90, 0) - Vec3(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((direction_from_angles(0, 90) - Vec3(0, 0, 1)).norm(), 1e-15);
}

TEST(LoadRecords, ParsesTheThreeKinds) {
  const auto segs = parse_load_records(records("Load uniaxial angles 30 0 strain 1e-3 steps 10\n"
                                               "Load shear angle 0 strain 2e-3 steps 5\n"
                                               "Load strain strain 1 2 3 4 5 6 steps 2\n"),
                                       SourceLoc{});
  ASSERT_EQ(segs.size(), 3u);
  EXPECT_EQ(segs[0].frame.driven, 0);
  EXPECT_NEAR(segs[0].frame.Q(0, 0), std::cos(std::numbers::pi / 6), 1e-15);
  EXPECT_EQ(segs[0].steps, 10);
  EXPECT_EQ(segs[1].frame.driven, 5);
  EXPECT_LT((segs[1].frame.R * Vec6::Unit(5) - Vec6::Unit(5)).norm(), 1e-15);  // angle 0: γ'_12 = γ_xy
  EXPECT_EQ(segs[2].frame.driven, -1);
  EXPECT_DOUBLE_EQ(segs[2].target_all[5], 6.0);
}

TEST(LoadRecords, ErrorsNameTheProblem) {
  auto msg = [](const std::string& text) {
    try {
      parse_load_records(records(text), SourceLoc{"t.in", 1, 1});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg("Load uniaxial direction 1 0 0 angles 0 0 strain 1e-3 steps 1\n").find("exactly one of"),
            std::string::npos);
  EXPECT_NE(msg("Load tension direction 1 0 0 strain 1e-3 steps 1\n").find("unknown load type 'tension'"),
            std::string::npos);
  EXPECT_NE(msg("Load shear plane 1 0 0 direction 2 0 0 strain 1e-3 steps 1\n").find("parallel"),
            std::string::npos);
  EXPECT_NE(msg("Load uniaxial direction 1 0 0 strain 1e-3\n").find("steps"), std::string::npos);
  EXPECT_NE(msg("Output dir \"x\"\n").find("at least one Load record"), std::string::npos);
}
