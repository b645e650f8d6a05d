#pragma once
/// The step controller of the quasi-static analysis (quasistatic.hpp): which
/// control drives the next step of a load segment — the driven strain, or after
/// the peak the dissipated energy (docs/model.md §6) — how large the step is,
/// and what an accepted or a rejected step changes. It owns the loop state that
/// a checkpoint keeps (QuasiStaticProgress) and has no equations: the solver
/// asks it for a StepPlan, solves, and reports back.
///
/// Transitions: strain control → dissipation control past the peak (the stress
/// fell for a step while damage grew) or when strain control stalls at the
/// smallest step; dissipation control → strain control when it overshoots the
/// segment's target or cannot go on at its smallest step; cut (halve the step)
/// on a rejection; grow (double it) after a run of easy steps; separated when a
/// loading step fails at the smallest size with the stress nearly gone.
#include <string>
#include <vector>

#include "analysis/quasistatic.hpp"

namespace linkfem {

/// What the next attempt solves.
struct StepPlan {
  bool dissipation = false;  ///< controlled by the dissipated energy (else by the strain)
  double lambda = 0;         ///< strain control: the segment's load parameter at the step's end
  Vec6 target = Vec6::Zero();   ///< strain control: the prescribed frame strains ...
  std::vector<int> prescribed;  ///< ... these components of them
  double tau = 0;            ///< dissipation control: the energy (per volume) to release
  double tau_previous = 0;   ///< that of the last step (0: none, no extrapolated predictor)
  double increment = 0;      ///< size of the step in driven strain (IMPL-EX ratio)
  double strain_level = 0;   ///< |driven strain| at the step's end (a stress scale)
};

class StepController {
 public:
  /// What follows a rejected attempt.
  enum class Next { Retry, BackToStrain, EnterDissipation, Separated, TooSmall };
  struct Rejection {
    Next next = Next::Retry;
    std::string notice;   ///< a line for the log (empty: none)
    std::string message;  ///< why the run ends (Separated, TooSmall)
  };

  explicit StepController(const QuasiStaticSettings& settings) : s_(settings) {}

  /// A fresh segment from the committed state `last` (frame strains eps_start).
  void begin_segment(size_t index, const LoadSegment& seg, const Vec6& eps_start, const StepResult& last,
                     long step);
  /// The segment p.segment again, from the loop state of a checkpoint.
  void resume_segment(const LoadSegment& seg, const QuasiStaticProgress& p);

  /// The segment's end is reached (frame strains x of the committed state).
  bool segment_done(const Vec6& x) const;
  StepPlan plan() const;
  /// The next attempt is the one force_cut_step rejects (testing); true once.
  bool take_forced_cut();
  /// The step is at its smallest size (strain control).
  bool at_smallest_step() const { return p_.factor <= s_.control.min_factor * (1 + 1e-12); }
  /// Dissipation control: the converged state (driven frame strain e, stress s,
  /// dissipated energy w) lies in the loading quadrant and releases energy.
  bool admissible(double e, double s, double w) const;
  /// Dissipation control went past the segment's target (frame strains x of
  /// the solution): finish the segment under strain control (true), or not.
  bool overshoots(const Vec6& x);
  /// An attempt was rejected (why, in words; stalled: Newton stalled, see
  /// stalled_newton()): cut the step, or change the control.
  Rejection reject(const std::string& why, bool stalled);
  /// The attempt was accepted: r (state of the solution, frame strains x) gets
  /// its step number, load values and energies, and the state moves on
  /// (growth, peak, the switch to dissipation control). Returns the result.
  StepResult accept(StepResult r, const StepPlan& plan, const Vec6& x);
  /// After accept(): the run stops here (stop_ratio), and why.
  bool stop() const { return !stop_message_.empty(); }
  const std::string& stop_message() const { return stop_message_; }

  bool dissipation() const { return p_.dissipation; }
  int driven() const { return kd_; }
  const StepResult& last() const { return p_.last; }
  double peak() const { return p_.peak; }
  const QuasiStaticProgress& progress() const { return p_; }

 private:
  void enter_dissipation(double tau0, double tau_previous);
  void back_to_strain();
  double lambda_of_last() const;

  const QuasiStaticSettings& s_;
  QuasiStaticProgress p_;
  const LoadSegment* seg_ = nullptr;
  int kd_ = -1;           // the driven frame component (-1: all six driven)
  double a0_ = 0;         // driven strain at the segment's start
  double dl_ = 1;         // nominal increment of λ
  bool loading_ = false;  // |driven strain| grows towards the target
  double dir_ = 1;        // sign of the driven strain's motion
  int cuts_ = 0;          // rejections since the last accepted step
  bool forced_done_ = false;
  long switched_at_ = -1;  // step after which strain control last handed over to dissipation control
  std::string stop_message_;
};

}  // namespace linkfem
