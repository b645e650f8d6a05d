#pragma once
/// Registry of analyses keyed by the deck's `Analysis TYPE`. An analysis declares
/// the parameters of its Analysis record and the extra record keywords it owns
/// (e.g. Load); prepare() validates all of them before any heavy work and returns
/// a runner. Register with
///   LINKFEM_REGISTER_ANALYSIS(homogenization, {"homogenization", params, {"Load"}, prepare});
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "registry/registry.hpp"
#include "deck/params.hpp"

namespace linkfem {

struct ModelInput;
struct Model;

/// What the command line asks of an analysis beyond its deck, passed in code
/// (PETSc's options database stays the user's).
struct RunOptions {
  std::string restart;         ///< --restart: the checkpoint to continue from ("" for none)
  std::string resume_command;  ///< this run's command, shell-quoted, to which "--restart CKPT" continues it
};

/// What a running analysis gets from the front end.
struct RunContext {
  Model& model;
  const ModelInput& input;
  std::string output_dir;   ///< created, writable
  bool root = true;         ///< this rank prints and writes shared files
  std::map<std::string, double> timings;  ///< set-up phases already measured (seconds)
  std::map<std::string, double> memory;   ///< peak memory at the end of the set-up (MiB)
  RunOptions options = {};
};

class AnalysisRunner {
 public:
  virtual ~AnalysisRunner() = default;
  /// Run on all ranks; returns the exit code (0 success). Errors: throws.
  virtual int run(RunContext& ctx) = 0;
};

struct AnalysisFactory {
  std::string name;
  std::function<ParamSpec()> params;                 ///< of the Analysis record
  std::vector<std::string> records;                  ///< record keywords owned by this analysis
  std::function<std::unique_ptr<AnalysisRunner>(const ModelInput&)> prepare;
  std::string doc;
  std::string origin = "built-in";
  /// false: the analysis makes its own models (a sweep over packings): its deck
  /// has no model records (Packing, Cell, Particle, Links, Link, Material) and
  /// the front end builds no Model (RunContext::model is an empty one).
  bool builds_model = true;
  /// true: a second run into the same output folder goes on with the first
  /// one's results (a sweep adds the rows its table lacks) instead of being
  /// refused as a folder holding another run (app/output_folder.hpp).
  bool resumes_in_folder = false;
};

class AnalysisRegistry : public Registry<AnalysisFactory> {
 public:
  static AnalysisRegistry& instance();

 private:
  AnalysisRegistry() : Registry("analysis") {}
};

bool register_analysis_or_die(AnalysisFactory f);

}  // namespace linkfem

#define LINKFEM_REGISTER_ANALYSIS(tag, ...) \
  static const bool linkfem_registered_analysis_##tag [[maybe_unused]] = \
      ::linkfem::register_analysis_or_die(::linkfem::AnalysisFactory __VA_ARGS__)
