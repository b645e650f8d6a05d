// `Analysis quasistatic`: load segments (Load records) under mixed macroscopic
// control, solved step by step with SNES; OUTDIR/steps.csv and OUTDIR/results.h5
// after every step, OUTDIR/checkpoint.h5 for a restart, and VTK files of
// particles and links at chosen steps.
#include <petscsys.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "analysis/quasistatic.hpp"
#include "analysis/quasistatic_checkpoint.hpp"
#include "analysis/quasistatic_load.hpp"
#include "analysis/quasistatic_report.hpp"
#include "analysis/quasistatic_solution.hpp"
#include "fem/linear_solver.hpp"
#include "model/model.hpp"
#include "model/model_input.hpp"
#include "output/crack_picture.hpp"
#include "output/hdf5_results.hpp"
#include "output/steps_csv.hpp"
#include "output/vtk_writer.hpp"
#include "registry/analysis_registry.hpp"
#include "util/collective_error.hpp"
#include "util/shell_quote.hpp"
#include "util/warnings.hpp"
#include "util/linkfem_option.hpp"

namespace linkfem {

namespace {

ParamSpec params() {
  ParamSpec s;
  s.word("tangent", {"consistent", "secant", "elastic"}, "Jacobian of the Newton iterations").text("consistent");
  s.word("integration", {"auto", "implicit", "implex"},
         "auto: implex when every material has an IMPL-EX update, implicit otherwise; implicit: each link's "
         "history follows its strain in the step (Newton on the tangent); implex: the stress from the history "
         "extrapolated from the last two steps (IMPL-EX), a linear system per step with a positive definite "
         "tangent, corrected at the step's load until its error is within implex_tolerance")
      .text("auto");
  s.real("implex_tolerance",
         "integration implex: the largest accepted difference of the Love-Weber stress of the implicit update "
         "from that of the extrapolated stresses, as a fraction of the peak (over it a step is corrected at its "
         "load, or cut)")
      .positive()
      .max(1.0)
      .value(1e-3);
  s.real("min_step", "smallest step as a fraction of the nominal increment; below it the run gives up")
      .positive()
      .max(1.0)
      .value(1.0 / 1024);
  s.integer("max_step", "largest step as a multiple of the nominal increment (a power of 2)").min(1).value(1);
  s.integer("easy_its", "a step with at most this many Newton iterations counts as easy").min(1).value(4);
  s.integer("grow_after", "consecutive easy steps before the step doubles").min(1).value(2);
  s.integer("secant_its",
            "iteration limit of the last retry of a strain-controlled step that Newton could not solve: the "
            "secant Jacobian (0: no such retry)")
      .min(0)
      .value(400);
  s.integer("direct_retry",
            "1: a step whose linear solve fails with an iterative preconditioner (the default beyond 200 particles) "
            "is retried with a direct factorisation (cells up to 4000 particles; larger ones cut the step); 0: such a "
            "step is cut (memory-bound cells)")
      .min(0)
      .max(1)
      .value(1);
  s.real("dissipation_stall_step",
         "under dissipation control, a step on which Newton stalls is halved down to this fraction of the first "
         "post-peak energy increment, then handed back to the driven strain (min_step or less: as other failures)")
      .positive()
      .max(1.0)
      .value(1.0 / 16);
  s.real("stop_ratio", "stop a loading segment once |S_load| < stop_ratio x its peak (0: run to the target)")
      .min(0.0)
      .max(1.0)
      .value(0.0);
  s.real("separated_ratio",
         "a loading step that fails at min_step once |S_load| < separated_ratio x its peak ends the run as "
         "separated (exit 0) instead of a failure")
      .min(0.0)
      .max(1.0)
      .value(0.02);
  s.integer("force_cut_step", "reject the first attempt of this step once (tests the step cutting); 0: never")
      .min(0)
      .value(0);
  s.word("control", {"auto", "strain"},
         "auto: driven strain up to the peak, then dissipation control (follows snap-backs; with integration implex "
         "the driven strain throughout); strain: always the driven strain")
      .text("auto");
  s.integer("vtk_every", "VTK output every this many steps (0: only the last step; -1: none)").min(-1).value(0);
  s.word("vtk_format", {"zlib", "raw", "ascii"},
         "encoding of the VTK files: appended binary, zlib-compressed (zlib) or not (raw), or ascii (slow, large)")
      .text("zlib");
  s.integer("crack_picture",
            "1: at the end of a run with broken links, OUTDIR/crack.png of the broken facets (scripts/plot_crack.py, "
            "python3-matplotlib); 0: none")
      .min(0)
      .max(1)
      .value(1);
  s.integer("checkpoint_every", "OUTDIR/checkpoint.h5 every this many steps and at the end (0: none)")
      .min(0)
      .value(1);
  s.check([](const ParamValues& v) {
    const long m = v.integer("max_step");
    if (m & (m - 1)) throw v.error("max_step", "max_step must be a power of 2 (got " + std::to_string(m) + ")");
  });
  return s;
}

std::string signal_name(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGHUP ? "SIGHUP" : "SIGTERM";
}

/// Thrown from on_step to end the run after the step that -linkfem_stop_after_step names.
struct StopRequested {};

/// SIGINT/SIGTERM/SIGHUP (Ctrl-C, a batch system's time limit, a closed
/// terminal): remembered here and acted on after the current step is
/// committed, so the run ends with a checkpoint of that step and a message
/// instead of losing it.
volatile std::sig_atomic_t g_signal = 0;
extern "C" void remember_signal(int sig) { g_signal = sig; }

class SignalGuard {
 public:
  SignalGuard() {
    struct sigaction sa {};
    sa.sa_handler = remember_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
    sigaction(SIGHUP, &sa, &old_hup_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    sigaction(SIGHUP, &old_hup_, nullptr);
  }
  /// The signal any rank received (collective), 0 if none.
  static int received(MPI_Comm comm) {
    int mine = g_signal, any = 0;
    MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, comm);
    return any;
  }

 private:
  struct sigaction old_int_ {}, old_term_ {}, old_hup_ {};
};

class QuasiStaticRunner : public AnalysisRunner {
 public:
  QuasiStaticRunner(QuasiStaticSettings s, std::vector<LoadSegment> segs, long vtk_every, VtkEncoding vtk_format,
                    bool crack_picture, long checkpoint_every)
      : settings_(s),
        segments_(std::move(segs)),
        vtk_every_(vtk_every),
        vtk_format_(vtk_format),
        crack_picture_(crack_picture),
        checkpoint_every_(checkpoint_every) {}

  int run(RunContext& ctx) override {
    settings_.stabilization = stabilization_from_options();
    const SignalGuard signals;
    QuasiStaticSolver solver(ctx.model, settings_);
    const std::filesystem::path out(ctx.output_dir);
    // Restart (linkfem DECK --restart FILE.h5): the state of the checkpointed
    // step, read before this run writes its own checkpoint.
    const std::string& restart = ctx.options.restart;
    long resume_step = 0;
    std::string restart_rows;
    if (!restart.empty()) {
      // A particle or link the checkpoint lacks is seen by its owner only.
      Checkpoint c;
      agree_on_input_errors(ctx.model.comm, [&] { c = read_checkpoint(restart, ctx.model); });
      if (ctx.root && c.deck_text != ctx.input.deck_text)
        std::fprintf(stderr, "linkfem: warning: the deck differs from the one that wrote %s\n", restart.c_str());
      resume_step = c.progress.step;
      restart_rows = c.own_rows_only ? " (each rank read its own rows)" : " (the writer's partition differs: every rank read all rows)";
      // (Links without history, e.g. LinkElastic, have nothing to extrapolate from.)
      int missing = c.previous_history.size() != c.history.size() ? 1 : 0;
      MPI_Allreduce(MPI_IN_PLACE, &missing, 1, MPI_INT, MPI_MAX, ctx.model.comm);
      if (settings_.integration == Integration::Implex && missing && c.progress.step > 0)
        throw InputError("--restart: '" + restart +
                         "' has no links/history_previous, which integration implex extrapolates from (written "
                         "by an older linkfem)");
      solver.restore(c.progress, c.xc, c.xp, c.history, c.previous_history);
    }
    const PetscInt stop_after = read_option(opts::stop_after_step).value_or(0);  // 0: never
    Hdf5Results h5(ctx.model, (out / "results.h5").string(), ctx.input.deck_text, ctx.input.deck_path, resume_step);
    const std::string checkpoint = (out / "checkpoint.h5").string();
    long last_checkpoint = resume_step;
    std::unique_ptr<StepsCsv> csv;
    StepResult peak, last;  // of the whole curve: a restart's summary counts the steps before it
    if (ctx.root) {
      // A restart in the same folder keeps the rows up to the checkpointed step.
      const auto before = read_steps_csv((out / "steps.csv").string(), resume_step);
      csv = std::make_unique<StepsCsv>((out / "steps.csv").string());
      for (const auto& r : before) {
        csv->write(r);
        if (std::abs(r.S_load) > std::abs(peak.S_load)) peak = r;
        last = r;
      }
    }
    std::unique_ptr<VtkSeries> vtk;
    if (vtk_every_ >= 0)
      vtk = std::make_unique<VtkSeries>(ctx.model, ctx.output_dir, ctx.root, vtk_format_, resume_step);
    QuasiStaticReport report(ctx.root, (out / "solver.log").string(), segments_, resume_step > 0);
    // Rejected attempts (with the SNES/KSP reasons in words, or what was not
    // finite): into solver.log as they happen, summarised per step on stdout.
    solver.set_notice([&](const std::string& line) { report.notice(line); });
    report.line("quasistatic: " + std::to_string(ctx.model.stats.n_particles) + " particles, " +
                std::to_string(ctx.model.stats.n_links) + " links, " + std::to_string(segments_.size()) +
                " load segment(s), " + solver.solver_description());
    report.line(std::string("integration: ") + (settings_.integration == Integration::Implex ? "implex" : "implicit") +
                " (" + settings_.integration_reason + ")");
    if (resume_step > 0)
      report.line("restart: continuing after step " + std::to_string(resume_step) + " of " + restart + restart_rows);
    long last_vtk = -1;
    CommittedSolution solution;  // what the writers see of the solver
    auto on_step = [&](const StepResult& r) {
      if (std::abs(r.S_load) > std::abs(peak.S_load)) peak = r;
      if (ctx.root) csv->write(r);
      report.step(r, std::abs(peak.S_load));
      last = r;
      solution.capture(solver);
      if (vtk && vtk_every_ > 0 && r.step % vtk_every_ == 0) {
        vtk->write(solution.view(), r.step);
        last_vtk = r.step;
      }
      h5.write_step(solution.view(), r);
      if (checkpoint_every_ > 0 && r.step % checkpoint_every_ == 0) {
        write_checkpoint(checkpoint, solver, ctx.input.deck_text);
        last_checkpoint = r.step;
      }
      if (stop_after > 0 && r.step == stop_after) throw StopRequested{};
      if ((signal_ = SignalGuard::received(ctx.model.comm)) != 0) throw StopRequested{};
    };
    std::string message;
    QuasiStaticOutcome outcome = QuasiStaticOutcome::Completed;
    try {
      outcome = solver.run(segments_, on_step, &message);
    } catch (const StopRequested&) {
      outcome = QuasiStaticOutcome::Stopped;
      // With a checkpoint: the command that continues the run in this folder, safe to paste.
      const std::string where =
          checkpoint_every_ > 0 ? "checkpoint " + checkpoint + " (continue with: " + ctx.options.resume_command +
                                      " --restart " + shell_quoted(checkpoint) + ")"
                                : "no checkpoint (checkpoint_every 0): the " + std::to_string(last.step) +
                                      " steps done are in " + (out / "steps.csv").string();
      message = (signal_ ? "interrupted by " + signal_name(signal_) + " after step " + std::to_string(last.step)
                         : "after step " + std::to_string(stop_after) + " as asked (-linkfem_stop_after_step)") +
                "; " + where;
    }
    if (checkpoint_every_ > 0 && last.step > last_checkpoint) write_checkpoint(checkpoint, solver, ctx.input.deck_text);
    if (vtk && last.step > 0 && last_vtk != last.step) {
      solution.capture(solver);
      vtk->write(solution.view(), last.step);
    }
    if (vtk) vtk->finish();
    report.finish();
    h5.close();  // the crack picture reads it
    const std::string crack = (out / "crack.png").string();
    const bool picture =
        crack_picture_ && ctx.root && last.n_broken > 0 && !signal_ && draw_crack_picture(h5.path(), crack);
    if (ctx.root) {
      std::printf("peak: S_load = %.6e at E_load = %.6e (step %ld); end: w_ext = %.6e, dissipated = %.6e "
                  "(w_ext - w_stored), of which the links' own damage and slip work (the fracture energy) %.6e\n",
                  peak.S_load, peak.E_load, peak.step, last.w_ext, last.dissipated, last.w_links);
      if (const std::string w = energy_balance_warning(last); !w.empty()) {
        std::printf("warning: %s\n", w.c_str());
        warn(w);
      }
      if (peak.step == 1 && last.step > 1) {
        // The curve fell after its first step: the peak lies somewhere in (0, E_load of step 1].
        char w[400];
        std::snprintf(w, sizeof w,
                      "the peak is at step 1, the first step: the load went past it within one step (E_load 0 to "
                      "%.3e), so the peak stress and strain are not resolved; use more steps or a smaller strain",
                      peak.E_load);
        std::printf("warning: %s\n", w);
        warn(w);
      }
      const SolverWork& work = solver.work();
      const double its = double(std::max(1L, work.newton_its));
      std::printf("solver work: %ld Newton iterations, %ld Krylov iterations (%.1f per Newton iteration), %ld "
                  "preconditioner set-ups (%.3f per Newton iteration), %ld IMPL-EX corrections; %.1f s in the "
                  "solver: %.0f %% assembly, %.0f %% preconditioner set-up, %.0f %% Krylov and the rest\n",
                  work.newton_its, work.krylov_its, double(work.krylov_its) / its, work.pc_setups, double(work.pc_setups) / its,
                  work.relaxations, work.total_s, 100 * work.assembly_s / std::max(work.total_s, 1e-300),
                  100 * work.pc_setup_s / std::max(work.total_s, 1e-300),
                  100 * (work.total_s - work.assembly_s - work.pc_setup_s) / std::max(work.total_s, 1e-300));
      if (outcome == QuasiStaticOutcome::Stopped) std::printf("stopped: %s\n", message.c_str());
      if (outcome == QuasiStaticOutcome::Separated) std::printf("%s\n", message.c_str());
      if (picture) std::printf("crack picture: %s (%ld broken links)\n", crack.c_str(), last.n_broken);
      std::printf("results: %s\n", (out / "steps.csv").string().c_str());
      std::fflush(stdout);
      if (outcome == QuasiStaticOutcome::StepTooSmall)
        std::fprintf(stderr, "linkfem: quasistatic: giving up: %s; the %ld steps done are in %s\n", message.c_str(),
                     last.step, (out / "steps.csv").string().c_str());
    }
    if (signal_) return 128 + signal_;
    return outcome == QuasiStaticOutcome::StepTooSmall ? 4 : 0;
  }

 private:
  QuasiStaticSettings settings_;
  std::vector<LoadSegment> segments_;
  long vtk_every_;
  VtkEncoding vtk_format_;
  bool crack_picture_;
  long checkpoint_every_;
  int signal_ = 0;
};

std::unique_ptr<AnalysisRunner> prepare(const ModelInput& in) {
  const ParamValues& p = in.analysis_params;
  QuasiStaticSettings s;
  const std::string& t = p.string("tangent");
  s.tangent = t == "secant" ? TangentKind::Secant : t == "elastic" ? TangentKind::Elastic : TangentKind::Consistent;
  const std::string& integration = p.string("integration");
  s.integration = integration == "implicit" ? Integration::Implicit : Integration::Implex;
  s.integration_reason = integration == "auto" ? "auto: every material has an IMPL-EX update" : "as asked";
  for (const auto& [id, m] : in.materials) {
    if (m.material->supports_extrapolation() || s.integration == Integration::Implicit) continue;
    const std::string which = "material " + std::to_string(id) + " (" + m.type + ")";
    if (integration == "implex")
      throw InputError(m.loc, which + " has no IMPL-EX stress update (LinkMaterial::evaluate_extrapolated), which "
                                      "'integration implex' needs; use 'integration implicit'");
    s.integration = Integration::Implicit;
    s.integration_reason = "auto: " + which + " has no IMPL-EX update";
  }
  s.implex_tolerance = p.real("implex_tolerance");
  s.control.min_factor = p.real("min_step");
  s.control.max_factor = double(p.integer("max_step"));
  s.control.easy_iterations = int(p.integer("easy_its"));
  s.control.grow_after = int(p.integer("grow_after"));
  s.control.secant_max_it = int(p.integer("secant_its"));
  s.control.dissipation_stall_factor = p.real("dissipation_stall_step");
  s.control.direct_retry = p.integer("direct_retry") == 1;
  s.control.force_cut_step = p.integer("force_cut_step");
  s.stop_ratio = p.real("stop_ratio");
  s.separated_ratio = p.real("separated_ratio");
  s.dissipation_after_peak = p.string("control") == "auto";  // (not with IMPL-EX: QuasiStaticSolver)
  auto segs = parse_load_records(in.analysis_records, p.record_loc());
  const std::string& vf = p.string("vtk_format");
  const VtkEncoding vtk_format = vf == "ascii" ? VtkEncoding::Ascii : vf == "raw" ? VtkEncoding::Raw : VtkEncoding::Zlib;
  return std::make_unique<QuasiStaticRunner>(s, std::move(segs), p.integer("vtk_every"), vtk_format,
                                             p.integer("crack_picture") == 1, p.integer("checkpoint_every"));
}

}  // namespace

LINKFEM_REGISTER_ANALYSIS(quasistatic,
                          {"quasistatic", params, {"Load"}, prepare,
                           "incremental nonlinear analysis (SNES) under mixed macroscopic control in a rotated frame"});

}  // namespace linkfem
