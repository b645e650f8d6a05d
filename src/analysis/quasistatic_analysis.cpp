// `Analysis quasistatic`: load segments (Load records) under mixed macroscopic
// control, solved step by step with SNES; OUTDIR/steps.csv after every step and
// VTK files of particles and links at chosen steps.
#include <petscsys.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "analysis/quasistatic.hpp"
#include "analysis/quasistatic_load.hpp"
#include "fem/linear_solver.hpp"
#include "model/model.hpp"
#include "model/model_input.hpp"
#include "output/steps_csv.hpp"
#include "output/vtk_writer.hpp"
#include "registry/analysis_registry.hpp"

namespace linkfem {

namespace {

ParamSpec params() {
  ParamSpec s;
  s.word("tangent", {"consistent", "secant", "elastic"}, "Jacobian of the Newton iterations").text("consistent");
  s.real("min_step", "smallest step as a fraction of the nominal increment; below it the run gives up")
      .positive()
      .max(1.0)
      .value(1.0 / 1024);
  s.integer("max_step", "largest step as a multiple of the nominal increment (a power of 2)").min(1).value(1);
  s.integer("easy_its", "a step with at most this many Newton iterations counts as easy").min(1).value(4);
  s.integer("grow_after", "consecutive easy steps before the step doubles").min(1).value(2);
  s.real("stop_ratio", "stop a loading segment once |S_load| < stop_ratio x its peak (0: run to the target)")
      .min(0.0)
      .max(1.0)
      .value(0.0);
  s.integer("force_cut_step", "reject the first attempt of this step once (tests the step cutting); 0: never")
      .min(0)
      .value(0);
  s.word("control", {"auto", "strain"},
         "auto: driven strain up to the peak, then dissipation control (follows snap-backs); strain: always the "
         "driven strain")
      .text("auto");
  s.integer("vtk_every", "VTK output every this many steps (0: only the last step; -1: none)").min(-1).value(0);
  s.check([](const ParamValues& v) {
    const long m = v.integer("max_step");
    if (m & (m - 1)) throw v.error("max_step", "max_step must be a power of 2 (got " + std::to_string(m) + ")");
  });
  return s;
}

class QuasiStaticRunner : public AnalysisRunner {
 public:
  QuasiStaticRunner(QuasiStaticSettings s, std::vector<LoadSegment> segs, long vtk_every)
      : settings_(s), segments_(std::move(segs)), vtk_every_(vtk_every) {}

  int run(RunContext& ctx) override {
    settings_.stabilization = stabilization_from_options();
    QuasiStaticSolver solver(ctx.model, settings_);
    const std::filesystem::path out(ctx.output_dir);
    std::unique_ptr<StepsCsv> csv;
    if (ctx.root) csv = std::make_unique<StepsCsv>((out / "steps.csv").string());
    std::unique_ptr<VtkSeries> vtk;
    if (vtk_every_ >= 0) vtk = std::make_unique<VtkSeries>(ctx.model, ctx.output_dir, ctx.root);
    if (ctx.root) {
      std::printf("quasistatic: %ld particles, %ld links, %zu load segment(s), %s\n", long(ctx.model.stats.n_particles),
                  long(ctx.model.stats.n_links), segments_.size(), solver.solver_description().c_str());
      std::printf("%6s %3s %14s %14s %4s %4s %8s %3s %s\n", "step", "seg", "E_load", "S_load", "its", "kits",
                  "damaged", "cut", "ctl");
      std::fflush(stdout);
    }
    StepResult peak, last;
    long last_vtk = -1;
    auto on_step = [&](const StepResult& r) {
      if (ctx.root) {
        csv->write(r);
        std::printf("%6ld %3d %14.6e %14.6e %4d %4d %8ld %3d %s\n", r.step, r.segment, r.E_load, r.S_load,
                    r.snes_its, r.ksp_its, r.n_damaged, r.cuts, r.dissipation_control ? "D" : "E");
        std::fflush(stdout);
      }
      if (std::abs(r.S_load) > std::abs(peak.S_load)) peak = r;
      last = r;
      if (vtk && vtk_every_ > 0 && r.step % vtk_every_ == 0) {
        vtk->write(solver, r);
        last_vtk = r.step;
      }
    };
    std::string message;
    const QuasiStaticOutcome outcome = solver.run(segments_, on_step, &message);
    if (vtk && last.step > 0 && last_vtk != last.step) vtk->write(solver, last);
    if (vtk) vtk->finish();
    if (ctx.root) {
      std::printf("peak: S_load = %.6e at E_load = %.6e (step %ld); end: w_ext = %.6e, dissipated = %.6e\n",
                  peak.S_load, peak.E_load, peak.step, last.w_ext, last.dissipated);
      if (outcome == QuasiStaticOutcome::Stopped) std::printf("stopped: %s\n", message.c_str());
      std::printf("results: %s\n", (out / "steps.csv").string().c_str());
      std::fflush(stdout);
      if (outcome == QuasiStaticOutcome::StepTooSmall)
        std::fprintf(stderr, "linkfem: quasistatic: giving up: %s; the %ld steps done are in %s\n", message.c_str(),
                     last.step, (out / "steps.csv").string().c_str());
    }
    return outcome == QuasiStaticOutcome::StepTooSmall ? 4 : 0;
  }

 private:
  QuasiStaticSettings settings_;
  std::vector<LoadSegment> segments_;
  long vtk_every_;
};

std::unique_ptr<AnalysisRunner> prepare(const ModelInput& in) {
  const ParamValues& p = in.analysis_params;
  QuasiStaticSettings s;
  const std::string& t = p.string("tangent");
  s.tangent = t == "secant" ? TangentKind::Secant : t == "elastic" ? TangentKind::Elastic : TangentKind::Consistent;
  s.control.min_factor = p.real("min_step");
  s.control.max_factor = double(p.integer("max_step"));
  s.control.easy_iterations = int(p.integer("easy_its"));
  s.control.grow_after = int(p.integer("grow_after"));
  s.control.force_cut_step = p.integer("force_cut_step");
  s.stop_ratio = p.real("stop_ratio");
  s.dissipation_after_peak = p.string("control") == "auto";
  auto segs = parse_load_records(in.analysis_records, p.record_loc());
  return std::make_unique<QuasiStaticRunner>(s, std::move(segs), p.integer("vtk_every"));
}

}  // namespace

LINKFEM_REGISTER_ANALYSIS(quasistatic,
                          {"quasistatic", params, {"Load"}, prepare,
                           "incremental nonlinear analysis (SNES) under mixed macroscopic control in a rotated frame"});

}  // namespace linkfem
