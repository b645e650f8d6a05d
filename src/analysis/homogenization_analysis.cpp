// `Analysis homogenization`: D_e and the elastic constants of the cell, printed
// as a summary and written to OUTDIR/homogenization.json.
#include <cstdio>
#include <filesystem>

#include "analysis/homogenization.hpp"
#include "model/model_input.hpp"
#include "output/homogenization_report.hpp"
#include "registry/analysis_registry.hpp"

namespace linkfem {

namespace {

class HomogenizationRunner : public AnalysisRunner {
 public:
  int run(RunContext& ctx) override {
    auto progress = [&](const std::string& line) {
      if (!ctx.root) return;
      std::printf("  homogenization: %s\n", line.c_str());
      std::fflush(stdout);
    };
    HomogenizationResult res = homogenize(ctx.model, progress);
    for (const auto& [k, v] : ctx.timings) res.timings[k] = v;
    for (const auto& [k, v] : ctx.memory) res.memory[k] = v;
    const double t0 = MPI_Wtime();
    if (ctx.root) {
      const std::string path = (std::filesystem::path(ctx.output_dir) / "homogenization.json").string();
      res.timings["output"] = 0;
      write_homogenization_json(path, ctx.model, res);
      res.timings["output"] = MPI_Wtime() - t0;
      std::fputs(homogenization_summary(ctx.model, ctx.input, res).c_str(), stdout);
      std::printf("results: %s\n", path.c_str());
      std::fflush(stdout);
    }
    return 0;
  }
};

ParamSpec params() { return {}; }

std::unique_ptr<AnalysisRunner> prepare(const ModelInput&) { return std::make_unique<HomogenizationRunner>(); }

}  // namespace

LINKFEM_REGISTER_ANALYSIS(homogenization,
                          {"homogenization", params, {}, prepare,
                           "elastic homogenization: six unit strains -> D_e, E, nu, G, isotropy measures"});

}  // namespace linkfem
