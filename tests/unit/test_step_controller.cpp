// The step controller of the quasi-static analysis
// (src/analysis/quasistatic_step_controller.hpp): its named transitions on a
// hand-made load path, each against the value the rule gives by hand —
// the plan under strain control, cut and growth, the switch to dissipation
// control past the peak (Δτ = ½ (S₁ Δε − ε₁ ΔS) of the last step, docs/model.md §6),
// the switch when strain control stalls at its smallest step, back to strain
// control, the overshoot of the target, separation and stop_ratio.
#include <gtest/gtest.h>

#include "analysis/quasistatic_step_controller.hpp"

using namespace linkfem;

namespace {

LoadSegment tension(double target, long steps) {
  LoadSegment seg;
  seg.frame.driven = 0;
  seg.target = target;
  seg.steps = steps;
  seg.loc.line = 7;
  return seg;
}

// The solver's state after a step: driven strain e, stress s, damaged links n.
StepResult state(double e, double s, long n, int newton = 1) {
  StepResult r;
  r.E[0] = e;
  r.S[0] = s;
  r.S_frame[0] = s;
  r.n_damaged = n;
  r.snes_its = newton;
  r.w_stored = 0.5 * e * s;
  return r;
}

Vec6 frame(double e) {
  Vec6 x = Vec6::Zero();
  x[0] = e;
  return x;
}

// Accept the plan's step with stress s and n damaged links.
StepResult take(StepController& c, double s, long n, int newton = 1) {
  const StepPlan p = c.plan();
  return c.accept(state(p.target[0], s, n, newton), p, frame(p.target[0]));
}

}  // namespace

TEST(StepController, StrainControlPlansTheNominalIncrementsAndGrows) {
  QuasiStaticSettings s;
  s.control.max_factor = 2;
  StepController c(s);
  const LoadSegment seg = tension(1e-3, 10);
  c.begin_segment(0, seg, Vec6::Zero(), StepResult{}, 0);
  StepPlan p = c.plan();
  EXPECT_FALSE(p.dissipation);
  EXPECT_DOUBLE_EQ(p.target[0], 1e-4);
  ASSERT_EQ(p.prescribed.size(), 1u);
  EXPECT_DOUBLE_EQ(p.increment, 1e-4);
  // Two easy steps (grow_after 2) at λ = 0.2, a multiple of 2 × 0.1: the step doubles.
  take(c, 1e-4, 0);
  take(c, 2e-4, 0);
  EXPECT_DOUBLE_EQ(c.plan().target[0], 4e-4);
  EXPECT_EQ(c.progress().step, 2);
  EXPECT_DOUBLE_EQ(c.peak(), 2e-4);
}

TEST(StepController, CutHalvesTheStepAndSaysSo) {
  QuasiStaticSettings s;
  StepController c(s);
  const LoadSegment seg = tension(1e-3, 10);
  c.begin_segment(0, seg, Vec6::Zero(), StepResult{}, 0);
  const StepController::Rejection r = c.reject("DIVERGED_LINE_SEARCH after 3 Newton iterations", true);
  EXPECT_EQ(r.next, StepController::Next::Retry);
  EXPECT_EQ(r.notice,
            "cut: step 1 rejected (DIVERGED_LINE_SEARCH after 3 Newton iterations); retrying with 0.5 x the "
            "nominal increment");
  EXPECT_DOUBLE_EQ(c.plan().target[0], 0.5e-4);
  take(c, 1e-4, 0);
  EXPECT_EQ(c.last().cuts, 1);
}

TEST(StepController, PastThePeakDissipationControlWithTheLastStepsEnergy) {
  QuasiStaticSettings s;
  StepController c(s);
  const LoadSegment seg = tension(1e-3, 10);
  c.begin_segment(0, seg, Vec6::Zero(), StepResult{}, 0);
  take(c, 1.0e-4, 0);
  take(c, 1.5e-4, 3);   // peak
  EXPECT_FALSE(c.dissipation());
  take(c, 1.2e-4, 9);   // the stress falls while damage grows
  ASSERT_TRUE(c.dissipation());
  // ½ (S₁ (ε₂ − ε₁) − ε₁ (S₂ − S₁)) with (ε₁, S₁) = (2e-4, 1.5e-4), (ε₂, S₂) = (3e-4, 1.2e-4).
  const double g = 0.5 * (1.5e-4 * 1e-4 - 2e-4 * (1.2e-4 - 1.5e-4));
  const StepPlan p = c.plan();
  EXPECT_TRUE(p.dissipation);
  EXPECT_DOUBLE_EQ(p.tau, g);
  EXPECT_DOUBLE_EQ(p.tau_previous, g);
  EXPECT_TRUE(c.admissible(3.1e-4, 1.1e-4, c.last().dissipated + 1e-12));
  EXPECT_FALSE(c.admissible(-1e-5, 1.1e-4, c.last().dissipated));  // left the loading quadrant
  // Past the target: the rest of the segment under strain control, from λ of the last step.
  EXPECT_TRUE(c.overshoots(frame(1.1e-3)));
  EXPECT_FALSE(c.dissipation());
  EXPECT_DOUBLE_EQ(c.plan().target[0], 1e-3);  // (1 − 0.3) / 0.1 = 7 nominal increments at once
}

TEST(StepController, StallAtTheSmallestStepSwitchesThenGoesBack) {
  QuasiStaticSettings s;
  s.control.min_factor = 0.25;
  StepController c(s);
  const LoadSegment seg = tension(1e-3, 10);
  c.begin_segment(0, seg, Vec6::Zero(), StepResult{}, 0);
  take(c, 1.0e-4, 0);
  take(c, 1.5e-4, 2);
  EXPECT_EQ(c.reject("x", false).next, StepController::Next::Retry);  // 0.5
  EXPECT_EQ(c.reject("x", false).next, StepController::Next::Retry);  // 0.25
  const StepController::Rejection r = c.reject("x", false);            // 0.125 < min
  EXPECT_EQ(r.next, StepController::Next::EnterDissipation);
  EXPECT_EQ(r.notice, "strain control stalls at step 3: dissipation control from here");
  EXPECT_DOUBLE_EQ(c.plan().tau, 0.5 * (1.0e-4 * 1e-4 - 1e-4 * (1.5e-4 - 1.0e-4)));
  // Dissipation control cut below its floor (min_factor 0.25 of Δτ): back to the strain.
  c.reject("x", false);
  c.reject("x", false);
  const StepController::Rejection back = c.reject("x", false);
  EXPECT_EQ(back.next, StepController::Next::BackToStrain);
  EXPECT_NE(back.notice.find("dissipation control ends, back to the driven strain"), std::string::npos);
  EXPECT_FALSE(c.dissipation());
  EXPECT_DOUBLE_EQ(c.plan().target[0], 3e-4);  // λ of the last step (0.2) + one nominal increment
  // The same committed step cannot switch twice: at the smallest step again it fails.
  c.reject("x", false);
  c.reject("x", false);
  const StepController::Rejection fail = c.reject("DIVERGED_MAX_IT", false);
  EXPECT_EQ(fail.next, StepController::Next::TooSmall);
  EXPECT_NE(fail.message.find("step 3 of load segment 1 (line 7) did not converge (DIVERGED_MAX_IT)"),
            std::string::npos);
}

TEST(StepController, FailureWithTheStressNearlyGoneIsSeparation) {
  QuasiStaticSettings s;
  s.control.min_factor = 0.5;
  s.dissipation_after_peak = false;  // as IMPL-EX runs
  StepController c(s);
  const LoadSegment seg = tension(1e-3, 10);
  c.begin_segment(0, seg, Vec6::Zero(), StepResult{}, 0);
  take(c, 1e-4, 0);
  take(c, 1e-6, 50);  // 1 % of the peak: below separated_ratio 0.02
  EXPECT_FALSE(c.dissipation());
  c.reject("x", false);
  const StepController::Rejection r = c.reject("DIVERGED_LINEAR_SOLVE", false);
  EXPECT_EQ(r.next, StepController::Next::Separated);
  EXPECT_NE(r.message.find("separated: |S_load| = 0.01 x its peak 0.0001"), std::string::npos) << r.message;
}

TEST(StepController, StopRatioEndsTheSegment) {
  QuasiStaticSettings s;
  s.stop_ratio = 0.05;
  StepController c(s);
  const LoadSegment seg = tension(1e-3, 10);
  c.begin_segment(0, seg, Vec6::Zero(), StepResult{}, 0);
  take(c, 1e-4, 0);
  EXPECT_FALSE(c.stop());
  take(c, 4e-6, 10);
  EXPECT_TRUE(c.stop());
  EXPECT_NE(c.stop_message().find("fell below 0.050000 x its peak"), std::string::npos) << c.stop_message();
}
