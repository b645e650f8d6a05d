#pragma once
/// Quasi-static incremental analysis (docs/model.md §5–6): load segments under
/// mixed macroscopic control in a rotated frame, each step solved by PETSc SNES
/// (Newton with line search by default; every -snes_/-ksp_/-pc_ option applies),
/// with adaptive step cutting and growth. No inertia, no damping.
///
/// Unknowns: x = (particle DOFs, frame strains ε'), the global strains being
/// E = R ε' (load_frame.hpp). With M = blockdiag(I, R): u = M x, the residual is
/// F(x) = Mᵀ f_int(M x) (its control rows are V·S' = V·Rᵀ S, the frame stress)
/// and the Jacobian Mᵀ K M (MatPtAP). Prescribed DOFs (pinned translations, the
/// driven frame strain) are rows diag·(x_i − x̄_i); the step's initial guess
/// already satisfies them, so their columns are zeroed as well (the Newton
/// update of a prescribed DOF is zero) and K's symmetry is kept. The free
/// frame-stress rows are solved to zero: that is the mixed control.
///
/// Where each part lives: run(), the step loop (plan → predict → solve and
/// judge → commit), in quasistatic.cpp; the choice of control, the step size
/// and their transitions in quasistatic_step_controller.*; M, the residual, the
/// Jacobian and the convergence test in quasistatic_mixed_control.cpp; the
/// retries of a failed Newton solve in quasistatic_retry.cpp; the linear
/// solver in quasistatic_preconditioner.cpp; IMPL-EX's error and corrections in
/// quasistatic_implex.cpp; the checkpoint in quasistatic_checkpoint.*.
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "analysis/load_frame.hpp"
#include "fem/assembler.hpp"
#include "fem/history.hpp"
#include "results/step_result.hpp"
#include "util/error.hpp"

namespace linkfem {

/// One load segment: from the current state, the driven frame strain moves
/// linearly to `target` in `steps` equal increments (or, when frame.driven is
/// -1, all six global strains move linearly to `target_all`).
struct LoadSegment {
  LoadFrame frame;
  double target = 0;               ///< driven frame strain at the end (engineering shear)
  Vec6 target_all = Vec6::Zero();  ///< global E at the end (frame.driven == -1)
  long steps = 1;
  SourceLoc loc;
};

struct StepControl {
  double min_factor = 1.0 / 1024;  ///< smallest step, as a fraction of the nominal increment
  double max_factor = 1.0;         ///< largest step (a power of 2)
  int easy_iterations = 4;         ///< a step with at most this many Newton iterations is easy
  int grow_after = 2;              ///< consecutive easy steps before the step doubles
  long force_cut_step = 0;         ///< step number whose first attempt is rejected (testing); 0: none
  /// Iteration limit of the last retry of a strain-controlled step, Newton
  /// with the secant Jacobian (quasistatic_retry.cpp); 0: no such retry.
  int secant_max_it = 400;
  /// Under dissipation control, a step on which Newton stalls (stalled_newton(),
  /// no domain error) is halved only down to this fraction of the first
  /// post-peak energy increment; the next such failure hands the step back to
  /// the driven strain (and its secant retry). Failures of other kinds are
  /// halved down to min_factor. min_factor or less: the same floor for all.
  double dissipation_stall_factor = 1.0 / 16;
  /// A step whose linear solve fails with an iterative preconditioner (the
  /// GAMG field split, the default beyond N = 200) is retried with a direct
  /// factorisation on cells up to kDirectRetryDofs, kept for the rest of that
  /// step's attempts but the secant one (quasistatic_preconditioner.cpp).
  /// Off, or on larger cells: such a step is cut.
  bool direct_retry = true;
};

/// How the link materials are integrated in a step: implicitly (the history of
/// the step's own strain, Newton on the consistent or secant tangent), or by
/// IMPL-EX (the stress from the history extrapolated from the last two steps,
/// LinkMaterial::evaluate_extrapolated; docs/validation.md "IMPL-EX"), whose system
/// is linear up to crack closure and keeps a positive definite tangent past the
/// peak, at the price of a first-order error in the step size.
enum class Integration { Implicit, Implex };

struct QuasiStaticSettings {
  TangentKind tangent = TangentKind::Consistent;
  Integration integration = Integration::Implicit;
  std::string integration_reason;  ///< why this integration (the summary says it)
  /// IMPL-EX error control: the error of a step is the difference of the
  /// Love–Weber stress of the implicit update at its solution from that of the
  /// extrapolated stresses, over the peak (extrapolation_error()). A step above
  /// it is corrected at its load (relax()), a few times, else cut; at min_step
  /// the corrections go on until it is within. A step needing at most one
  /// correction counts as easy for the growth of the step.
  double implex_tolerance = 1e-3;
  StepControl control;
  /// Stop a loading segment once |S_load| < stop_ratio · its peak (0: run to the target).
  double stop_ratio = 0;
  /// A loading segment whose step fails at the minimum size once |S_load| <
  /// separated_ratio · its peak ends as separated (not as a failure).
  double separated_ratio = 0.02;
  /// After the peak of a loading segment with one driven component, control the
  /// step by its dissipated energy instead of the driven strain (follows snap-backs).
  /// Ignored by IMPL-EX, which always drives the strain.
  bool dissipation_after_peak = true;
  double stabilization = 1e-8;  ///< see stabilised_copy()
};

/// Separated: a loading segment could not go on, but its driven stress had
/// already fallen below separated_ratio × its peak (complete separation).
enum class QuasiStaticOutcome { Completed, Stopped, Separated, StepTooSmall };

/// Where the step loop stands after a committed step: everything run() needs,
/// besides the solution vectors and the committed history, to go on from there
/// exactly as an uninterrupted run would (restart).
struct QuasiStaticProgress {
  long step = 0;         ///< committed steps so far
  size_t segment = 0;    ///< 0-based index of the load segment in progress
  Vec6 eps_start = Vec6::Zero();  ///< frame strains at the start of that segment
  double lambda = 0;     ///< load parameter reached in the segment, ∈ [0, 1]
  double factor = 1;     ///< current step as a fraction of the nominal increment
  int easy = 0;          ///< consecutive easy steps
  double peak = 0;       ///< |S_load| peak of the segment so far
  bool dissipation = false;       ///< the next step is dissipation controlled
  double tau0 = 0, tau_factor = 1, dis_tau_prev = 0;  ///< dissipation control (per volume)
  StepResult last, before_last;   ///< the last two committed steps
};

struct StepPlan;
class StepController;

/// Newton ran but did not get there (no domain error, no NaN): a fixed stall
/// of |F| or a cycle (line search exhausted, iteration limit, divergence), the
/// failures another way of iterating from the same predictor may mend and a
/// smaller step often does not (quasistatic_retry.cpp).
bool stalled_newton(SNESConvergedReason reason);

/// Where a run's linear-algebra work went (this rank's clock; counts agree
/// across ranks): Newton and Krylov iterations, preconditioner set-ups, and
/// seconds in assembly (residuals and Jacobians), preconditioner set-up and
/// the Krylov iterations.
struct SolverWork {
  long newton_its = 0, krylov_its = 0, pc_setups = 0, relaxations = 0;
  double assembly_s = 0, pc_setup_s = 0, krylov_s = 0, total_s = 0;
};

class QuasiStaticSolver {
 public:
  /// Collective. Builds the matrices and the SNES (options prefix none).
  QuasiStaticSolver(const Model& model, QuasiStaticSettings settings);
  ~QuasiStaticSolver();

  /// Run the segments in order. on_step runs on all ranks after every
  /// committed step (history committed, solution current). Returns how it
  /// ended; `message` says why when it did not complete.
  QuasiStaticOutcome run(const std::vector<LoadSegment>& segments,
                         const std::function<void(const StepResult&)>& on_step, std::string* message);

  const Model& model() const { return model_; }
  Assembler& assembler() { return *assembler_; }
  HistoryStore& history() { return history_; }
  /// Global displacement vector u = M x of the last committed step.
  Vec displacement() const { return u_; }
  /// Unknowns x (particle DOFs, frame strains) of the last and the one before
  /// the last committed step, and the loop position (for a checkpoint).
  Vec committed_unknowns() const { return xc_; }
  Vec previous_unknowns() const { return xp_; }
  const QuasiStaticProgress& progress() const { return progress_; }
  /// Make the next run() continue after a checkpointed step: `xc`, `xp` are this
  /// rank's parts of committed_unknowns() and previous_unknowns(), `history` the
  /// committed history of this rank's links (HistoryStore layout). Collective.
  /// `previous` the history committed one step before (IMPL-EX extrapolates
  /// from both; empty: the same as `history`).
  void restore(const QuasiStaticProgress& p, const std::vector<double>& xc, const std::vector<double>& xp,
               const std::vector<double>& history, const std::vector<double>& previous);
  /// Description of the SNES/KSP/PC in use.
  std::string solver_description() const;
  /// The work of run() so far.
  const SolverWork& work() const { return work_stats_; }
  /// Where run() reports each rejected attempt of a step (the SNES and KSP
  /// reasons in words, and what was not finite, if anything), one line each,
  /// on all ranks. Unset: silent.
  void set_notice(std::function<void(const std::string&)> notice) { notice_ = std::move(notice); }

 private:
  /// One attempt at a step, judged: converged, admissible under dissipation
  /// control, within the IMPL-EX tolerance (after corrections).
  struct Trial {
    bool ok = false;
    StepResult r;       ///< the state at the solution (when ok), with the solver's counts
    Vec6 x = Vec6::Zero();  ///< the frame strains of the solution (when ok)
    std::string why;    ///< why not ok, in words
    bool stalled = false;  ///< Newton stalled (stalled_newton()), no domain error
  };
  // The step loop of run(), in its order.
  void set_tolerances(const std::vector<LoadSegment>& segments);
  void begin_segment(const LoadSegment& seg, bool resuming);
  /// The prescribed rows and the residual for strain or dissipation control.
  void use_control(bool dissipation);
  /// The step's initial guess x_ = xbar_ and its tolerances, for the plan.
  void predict(const StepPlan& plan, const StepController& ctl);
  Trial solve_and_judge(const StepPlan& plan, StepController& ctl);
  /// The solution becomes the committed state (history, u, x).
  void commit();

  static PetscErrorCode form_function(SNES, Vec x, Vec F, void* ctx);
  /// SNES's own test, and then the free frame-stress rows (the mixed control)
  /// below free_tolerance_: a step is never committed with them unconverged.
  static PetscErrorCode converged(SNES, PetscInt it, PetscReal xnorm, PetscReal snorm, PetscReal fnorm,
                                  SNESConvergedReason* reason, void* ctx);
  double free_stress_residual(Vec F) const;
  /// Rebuild P from J (stabilised) and set up the preconditioner, unless the
  /// one in use still serves (quasistatic_preconditioner.cpp).
  void refresh_preconditioner(Mat J, Mat P);  // max |F| over the free control rows, on all ranks
  /// How the residual and Jacobian evaluate the materials in this attempt.
  Evaluation evaluation() const {
    return implex_ ? Evaluation::implex(implex_ratio_) : Evaluation::implicit(jacobian_kind_);
  }
  /// The Love–Weber average (1/V) Σ A L sym(t ⊗ n) of the link stresses at u
  /// evaluated as `how`, over every link of every rank (Voigt).
  Vec6 love_weber_stress(Vec u, const Evaluation& how);
  static PetscErrorCode form_jacobian(SNES, Vec x, Mat J, Mat P, void* ctx);
  void residual(Vec x, Vec F);
  void jacobian(Vec x, Mat J, Mat P);
  void build_frame_map();  // M_, the identity until set_frame()
  void set_frame(const LoadFrame& f);
  Vec6 control_values(Vec v) const;  // the 6 control-node entries, on all ranks
  void set_control_values(Vec v, const Vec6& e, const std::vector<int>& which);
  StepResult evaluate_state(Vec u);
  /// IMPL-EX: the ratio of the coming step's increment of the driven strain to
  /// the last one's (0 at a segment's first step: no extrapolation across a
  /// change of load path).
  double extrapolation_ratio(const StepResult& last, int segment, double planned) const;
  /// IMPL-EX: the extrapolation error of the solution u (implex_tolerance):
  /// the Love–Weber stress of the implicit update less that of the
  /// extrapolated stresses, all six components, over max(peak, |S|). Every
  /// link enters, interior ones too. Leaves the trial history as it was.
  double extrapolation_error(Vec u, const StepResult& r, double peak);
  /// IMPL-EX, a step over implex_tolerance: solve it again at the same load
  /// with the history of its solution until the error is within the
  /// tolerance (r, its, lits, solves updated), at most max_solves times, or
  /// say why not (false).
  bool relax(long step, double peak, int max_solves, StepResult* r, PetscInt* its, PetscInt* lits, int* solves,
             std::string* why);
  static constexpr int kStepRelaxations = 8, kMaxRelaxations = 100;
  /// A step at min_step whose corrections still change its stress by up to
  /// this multiple of implex_tolerance after kMaxRelaxations is accepted.
  static constexpr double kCycleTolerance = 10;
  /// The free frame-stress rows converge to this fraction of the stress level.
  static constexpr double kFreeStressTolerance = 1e-9;
  std::string nonfinite_residual(Vec x, Vec F);
  std::string rejection_reason(SNESConvergedReason reason, PetscInt its) const;
  /// One step from the predictor in x_ (= xbar_): SNES, then the retries of
  /// quasistatic_retry.cpp (full Newton steps; the secant Jacobian) while the
  /// failure is one they can mend. Returns the last reason; its, lits sum all
  /// attempts.
  SNESConvergedReason solve_step(long step, PetscInt* its, PetscInt* lits);
  SNESConvergedReason attempt(PetscInt* its, PetscInt* lits);
  /// After a failed attempt: switch to full Newton steps for one retry of the
  /// same step (true), or say that a retry would not help (false).
  bool fallback_line_search(SNESConvergedReason reason, PetscInt its, long step);
  /// After full steps failed too: switch to the secant Jacobian (true), or not.
  bool fallback_secant(SNESConvergedReason reason, PetscInt its, long step);
  void restore_line_search();
  /// After an attempt whose linear solve failed with an iterative
  /// preconditioner: swap in the factorising KSP (direct_ksp_) for this step
  /// (true), or not (false: it was a factorisation already, or the retry is off).
  bool fallback_direct(SNESConvergedReason reason, PetscInt its, long step);
  /// The SNES's own KSP back after fallback_direct() (nothing otherwise).
  void restore_preconditioner();
  static void use_direct_factorisation(PC pc);
  /// GAMG on the particle rows, the frame rows exactly (beyond kDirectDofs).
  void use_split_preconditioner(PC pc);
  /// The least iteration count of a linear solve that makes the next Newton
  /// iteration rebuild the preconditioner (jacobian()).
  static constexpr PetscInt kLagIterations = 15;
  /// Cells up to this many DOFs are factorised directly by default (N = 200).
  static constexpr PetscInt kDirectDofs = 1206;
  /// The largest system fallback_direct() factorises (N ≈ 4 000 particles).
  static constexpr PetscInt kDirectRetryDofs = 24006;

  const Model& model_;
  QuasiStaticSettings settings_;
  HistoryStore history_;
  std::unique_ptr<Assembler> assembler_;
  PetscMat Kg_, M_, Kr_, J_, P_;
  PetscVec x_, xc_, xp_, u_, fint_, shift_, xbar_, work_;
  PetscSNES snes_;
  std::vector<PetscInt> rows_;  // prescribed rows (this rank)
  std::vector<PetscInt> strain_rows_;  // those of strain control in the segment's frame
  double link_stiffness_ = 0;  // the largest k_N: a stress scale with the strain
  // Dissipation control (when active): the driven row k holds the constraint
  // ½(S_n Δε − ε_n ΔS) = Δτ on the driven frame pair (ε'_k, S'_k).
  bool dissipation_ = false;
  double dis_S_ = 0, dis_eps_ = 0, dis_tau_ = 0, dis_scale_ = 1;
  double diag_ = 1.0;
  int control_owner_ = 0;
  PetscInt e0_ = 0;
  LoadFrame frame_;
  bool kr_ready_ = false;
  QuasiStaticProgress progress_;  // after the last committed step
  bool resume_ = false;           // run() starts from progress_ (restore())
  // What the callbacks found wrong in the current attempt (NaN/inf, an
  // inadmissible state): set inside SNESSolve, read when the attempt fails.
  std::string fault_;
  std::exception_ptr thrown_;  // a C++ exception a callback caught (a plug-in's), rethrown after SNESSolve
  std::string line_search_;  // the SNES line search type in use (after options)
  PetscInt max_it_ = 25;     // the SNES iteration limit in use (after options)
  TangentKind jacobian_kind_ = TangentKind::Consistent;  // settings_.tangent, but Secant in that retry
  PetscKSP direct_ksp_;     // the factorisation of fallback_direct(), made when first needed
  PetscKSP iterative_ksp_;  // the SNES's own KSP while direct_ksp_ stands in for it
  bool direct_retry_ = false;   // this step fell back to the factorisation
  std::function<void(const std::string&)> notice_;
  bool implex_ = false;       // settings_.integration == Implex
  double implex_ratio_ = 0;   // IMPL-EX step ratio of the attempt in progress
  double free_tolerance_ = 0; // of the free control rows (forces: V × stress)
  // Preconditioner lagging: P_ (and with it the preconditioner) is rebuilt only
  // when the last linear solve took more than rebuild_its_ iterations or failed.
  bool rebuild_pc_ = true;
  PetscInt rebuild_its_ = 0;
  SolverWork work_stats_;
};

}  // namespace linkfem
