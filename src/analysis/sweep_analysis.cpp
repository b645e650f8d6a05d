// `Analysis sweep`: the micro–macro study of `linkfem sweep` from a deck. The
// deck's records fill the same SweepOptions (src/analysis/sweep_deck.hpp) and
// run_sweep() does the work, so both write the same CSV and resume alike. The
// CSV and the packing cache live in the output folder.
#include <cstdio>
#include <filesystem>

#include "analysis/sweep.hpp"
#include "analysis/sweep_deck.hpp"
#include "model/model.hpp"
#include "model/model_input.hpp"
#include "registry/analysis_registry.hpp"

namespace linkfem {

namespace {

class SweepRunner : public AnalysisRunner {
 public:
  explicit SweepRunner(SweepOptions opt) : opt_(std::move(opt)) {}

  int run(RunContext& ctx) override {
    SweepOptions o = opt_;
    const std::filesystem::path out(ctx.output_dir);
    o.csv = (out / o.csv).string();
    o.cache_dir = o.cache_dir.empty() ? default_cache_dir(o.csv) : (out / o.cache_dir).string();
    apply_sweep_petsc_options(o);
    ProgressLine progress(stdout);  // a deck's run reports on stdout, as a quasi-static one does
    if (ctx.root) {
      o.progress = [&](const ProgressState& s) { progress.report(s); };
      o.notice = [&](const std::string& s) { progress.message(s); };
    }
    const SweepSummary s = run_sweep(o, ctx.model.comm);
    progress.finish();
    if (ctx.root) {
      std::printf("%s\nresults: %s\n", sweep_summary_line(s, o.csv).c_str(), o.csv.c_str());
      std::fflush(stdout);
    }
    return 0;
  }

 private:
  SweepOptions opt_;
};

std::unique_ptr<AnalysisRunner> prepare(const ModelInput& in) {
  return std::make_unique<SweepRunner>(
      sweep_options_from_deck(in.analysis_params, in.analysis_records, in.deck_dir));
}

}  // namespace

LINKFEM_REGISTER_ANALYSIS(sweep,
                          {"sweep",
                           sweep_analysis_params,
                           {"Sweep"},
                           prepare,
                           "micro-macro sweep (as linkfem sweep): records 'Sweep n|seeds|packings|ratio|ksr "
                           "VALUES...' -> one CSV row per run",
                           "built-in",
                           false,
                           true});

}  // namespace linkfem
