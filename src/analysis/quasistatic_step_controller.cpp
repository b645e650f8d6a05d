#include "analysis/quasistatic_step_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace linkfem {

namespace {

bool is_power_of_two_multiple(double lambda, double unit) {
  const double q = lambda / unit;
  return std::abs(q - std::round(q)) < 1e-9;
}

// The energy released between two committed states of the driven pair, the
// first increment of dissipation control (docs/model.md §6).
double released_energy(const StepResult& a, const StepResult& b) {
  return 0.5 * (a.S_load * (b.E_load - a.E_load) - a.E_load * (b.S_load - a.S_load));
}

std::string number(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

void StepController::begin_segment(size_t index, const LoadSegment& seg, const Vec6& eps_start,
                                   const StepResult& last, long step) {
  QuasiStaticProgress p;
  p.step = step;
  p.segment = index;
  p.eps_start = eps_start;
  p.factor = std::min(1.0, s_.control.max_factor);
  p.last = p.before_last = last;
  resume_segment(seg, p);
}

void StepController::resume_segment(const LoadSegment& seg, const QuasiStaticProgress& p) {
  p_ = p;
  seg_ = &seg;
  kd_ = seg.frame.driven;
  a0_ = kd_ >= 0 ? p.eps_start[kd_] : 0.0;
  dl_ = 1.0 / double(seg.steps);
  loading_ = kd_ >= 0 && std::abs(seg.target) > std::abs(a0_);
  dir_ = seg.target >= a0_ ? 1.0 : -1.0;
  cuts_ = 0;
  forced_done_ = false;
  switched_at_ = -1;
  stop_message_.clear();
}

bool StepController::segment_done(const Vec6& x) const {
  if (p_.dissipation) return dir_ * (x[kd_] - seg_->target) >= 0;
  return p_.lambda >= 1.0 - 1e-12;
}

StepPlan StepController::plan() const {
  StepPlan plan;
  plan.dissipation = p_.dissipation;
  plan.lambda = p_.lambda;
  if (p_.dissipation) {
    plan.tau = p_.tau0 * p_.tau_factor;
    plan.tau_previous = p_.dis_tau_prev;
    plan.strain_level = std::abs(a0_ + p_.lambda * (seg_->target - a0_));
    return plan;
  }
  plan.lambda = std::min(1.0, p_.lambda + p_.factor * dl_);
  if (kd_ >= 0) {
    plan.target[kd_] = a0_ + plan.lambda * (seg_->target - a0_);
    plan.prescribed = {kd_};
    plan.increment = (plan.lambda - p_.lambda) * (seg_->target - a0_);
    plan.strain_level = std::abs(plan.target[kd_]);
  } else {
    plan.target = p_.eps_start + plan.lambda * (seg_->target_all - p_.eps_start);
    plan.prescribed = {0, 1, 2, 3, 4, 5};
    plan.increment = (plan.lambda - p_.lambda) * (seg_->target_all - p_.eps_start).norm();
    plan.strain_level = std::abs(p_.last.E_load);
  }
  return plan;
}

bool StepController::take_forced_cut() {
  if (forced_done_ || s_.control.force_cut_step != p_.step + 1) return false;
  forced_done_ = true;
  return true;
}

bool StepController::admissible(double e, double s, double w) const {
  return !(dir_ * e <= 0 || dir_ * s < 0 || w < p_.last.dissipated - 1e-12 * std::abs(p_.last.w_ext));
}

double StepController::lambda_of_last() const {
  return std::clamp((p_.last.E_load - a0_) / (seg_->target - a0_), 0.0, 1.0);
}

bool StepController::overshoots(const Vec6& x) {
  if (!p_.dissipation || dir_ * (x[kd_] - seg_->target) <= 0) return false;
  p_.dissipation = false;
  p_.lambda = lambda_of_last();
  p_.factor = std::max((1.0 - p_.lambda) / dl_, s_.control.min_factor);
  return true;
}

void StepController::enter_dissipation(double tau0, double tau_previous) {
  p_.dissipation = true;
  p_.tau0 = tau0;
  p_.dis_tau_prev = tau_previous;
  p_.tau_factor = 1;
  p_.easy = 0;
}

void StepController::back_to_strain() {
  p_.dissipation = false;
  p_.lambda = lambda_of_last();
  p_.factor = std::min(1.0, s_.control.max_factor);
  p_.easy = 0;
}

StepController::Rejection StepController::reject(const std::string& why, bool stalled) {
  ++cuts_;
  p_.easy = 0;
  double& f = p_.dissipation ? p_.tau_factor : p_.factor;
  f *= 0.5;
  // Under dissipation control a stall of Newton (a fixed |F| or a cycle:
  // links whose solution lies on the kink of (34), see "Following the
  // softening" in docs/validation.md) is halved only a few times: below that
  // the energy increments it passes advance the path by almost nothing and the
  // step fails at the minimum anyway, while strain control's secant retry
  // passes it.
  const bool stall = p_.dissipation && stalled;
  const double floor =
      stall ? std::max(s_.control.min_factor, s_.control.dissipation_stall_factor) : s_.control.min_factor;
  const bool too_small = f < floor * (1 - 1e-12);
  const std::string step = std::to_string(p_.step + 1);
  Rejection out;
  if (!too_small || p_.dissipation)
    out.notice = "cut: step " + step + " rejected (" + why + "); " +
                 (too_small ? std::string("dissipation control ends") +
                                  (stall && floor > s_.control.min_factor ? " (Newton stalls)" : "") +
                                  ", back to the driven strain"
                            : "retrying with " + number(f) +
                                  (p_.dissipation ? " x the energy increment" : " x the nominal increment"));
  if (!too_small) return out;
  if (p_.dissipation) {
    // Dissipation control cannot go on (e.g. nothing left to release).
    back_to_strain();
    out.next = Next::BackToStrain;
    return out;
  }
  // Strain control stalls at a limit point (a peak or a snap-back the stress
  // has not yet fallen before): dissipation control from here, once per
  // committed step, the energy of the last step as Δτ.
  const StepResult& last = p_.last;
  const double g = released_energy(p_.before_last, last);
  if (loading_ && s_.dissipation_after_peak && last.n_damaged > 0 && switched_at_ != p_.step) {
    switched_at_ = p_.step;
    enter_dissipation(g > 0 ? g : last.w_stored / 1024, g > 0 ? g : 0.0);
    out.next = Next::EnterDissipation;
    out.notice = "strain control stalls at step " + step + ": dissipation control from here";
    return out;
  }
  const std::string segment = std::to_string(p_.segment + 1);
  if (loading_ && p_.peak > 0 && last.n_damaged > 0 && std::abs(last.S_load) < s_.separated_ratio * p_.peak) {
    // The cell has come apart: what little stress is left cannot hold the free
    // macro strains (a crack through the cell makes them a near-mechanism).
    char text[160];
    std::snprintf(text, sizeof text, "separated: |S_load| = %.3g x its peak %.6g", std::abs(last.S_load) / p_.peak,
                  p_.peak);
    out.next = Next::Separated;
    out.message = "load segment " + segment + " " + text + " (< " + std::to_string(s_.separated_ratio) +
                  "); step " + step + " did not converge (" + why + ")";
    return out;
  }
  out.next = Next::TooSmall;
  out.message = "step " + step + " of load segment " + segment + " (line " + std::to_string(seg_->loc.line) +
                ") did not converge (" + why + ") even with the minimum step " +
                std::to_string(s_.control.min_factor) + " x the nominal increment";
  return out;
}

StepResult StepController::accept(StepResult r, const StepPlan& plan, const Vec6& x) {
  const StepResult& last = p_.last;
  r.step = ++p_.step;
  r.segment = int(p_.segment + 1);
  r.w_ext = last.w_ext + 0.5 * (last.S + r.S).dot(r.E - last.E);
  r.dissipated = r.w_ext - r.w_stored;
  r.dissipation_control = p_.dissipation;
  if (kd_ >= 0) {
    r.E_load = x[kd_];
    r.S_load = r.S_frame[kd_];
    r.increment = r.E_load - last.E_load;
  } else {
    Eigen::Index k = 0;
    (seg_->target_all - p_.eps_start).cwiseAbs().maxCoeff(&k);
    r.E_load = r.E[k];
    r.S_load = r.S[k];
    r.increment = plan.increment;
  }
  r.cuts = cuts_;
  p_.dis_tau_prev = p_.dissipation ? plan.tau : 0.0;
  p_.before_last = last;
  p_.last = r;
  p_.lambda = plan.lambda;
  cuts_ = 0;
  // Growth: double after a run of easy steps (IMPL-EX: and at most one
  // correction); under strain control stay on the grid of the doubled step so
  // that the nominal load levels are reached exactly.
  const bool accurate = s_.integration != Integration::Implex || r.corrections <= 1;
  p_.easy = r.snes_its <= s_.control.easy_iterations && accurate ? p_.easy + 1 : 0;
  if (p_.dissipation) {
    // Δτ may grow past its start value: once the crack runs, the cell mostly
    // unloads along its secant and each step releases far less energy than the
    // first post-peak step did. The cap is a fraction of the energy still
    // stored, which bounds what a step can release.
    const double tau_cap = std::max(p_.tau0 * s_.control.max_factor, r.w_stored / 16);
    if (p_.easy >= s_.control.grow_after && 2 * p_.tau0 * p_.tau_factor <= tau_cap * (1 + 1e-12)) {
      p_.tau_factor *= 2;
      p_.easy = 0;
    }
  } else if (p_.easy >= s_.control.grow_after && 2 * p_.factor <= s_.control.max_factor * (1 + 1e-12) &&
             is_power_of_two_multiple(p_.lambda, 2 * p_.factor * dl_)) {
    p_.factor *= 2;
    p_.easy = 0;
  }
  if (!loading_) return r;
  p_.peak = std::max(p_.peak, std::abs(r.S_load));
  if (s_.stop_ratio > 0 && p_.peak > 0 && std::abs(r.S_load) < s_.stop_ratio * p_.peak && r.n_damaged > 0) {
    stop_message_ = "load segment " + std::to_string(p_.segment + 1) + ": |S_load| fell below " +
                    std::to_string(s_.stop_ratio) + " x its peak " + std::to_string(p_.peak);
    return r;
  }
  // Past the peak (the stress fell for a step while damage grew): dissipation
  // control, its first increment the energy of the last step.
  const StepResult& before = p_.before_last;
  if (!p_.dissipation && s_.dissipation_after_peak && r.n_damaged > 0 &&
      std::abs(r.S_load) < std::abs(before.S_load) && std::abs(r.S_load) < p_.peak) {
    const double g = released_energy(before, r);
    if (g > 0) enter_dissipation(g, g);
  }
  return r;
}

}  // namespace linkfem
