// `linkfem DECK [-o OUTDIR] [--plugin LIB]... [--max-input-mb N] [--restart FILE.h5] [PETSc options]`
#include <petscsys.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "app/collective_io.hpp"
#include "app/commands.hpp"
#include "app/petsc_main.hpp"
#include "deck/record.hpp"
#include "model/build_model.hpp"
#include "model/model_input.hpp"
#include "registry/analysis_registry.hpp"
#include "registry/plugin_loader.hpp"
#include "util/collective_error.hpp"
#include "util/memory_usage.hpp"

namespace linkfem {

namespace {

struct CommandLine {
  std::string deck;
  std::string output_dir;  // overrides the deck's Output dir
  size_t max_input_bytes = size_t(256) << 20;
  std::vector<std::string> plugins;  // --plugin, loaded before the deck's own Plugin records
  std::string restart;               // --restart: a quasistatic checkpoint to continue from
};

/// Our own options; everything else is left to PETSc's options database.
CommandLine parse_command_line(int argc, char** argv) {
  CommandLine cl;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    auto next = [&]() -> std::string {
      if (a + 1 >= argc) throw InputError("option " + s + " needs a value");
      return argv[++a];
    };
    if (s == "-o" || s == "--output") {
      cl.output_dir = next();
    } else if (s == "--plugin") {
      cl.plugins.push_back(next());
    } else if (s == "--restart") {
      cl.restart = next();
    } else if (s == "--max-input-mb") {
      const std::string v = next();
      char* end = nullptr;
      const double mb = std::strtod(v.c_str(), &end);
      if (*end || !(mb > 0)) throw InputError("--max-input-mb expects a positive number, got '" + v + "'");
      cl.max_input_bytes = size_t(mb * 1024 * 1024);
    } else if (s.size() > 1 && s[0] == '-') {
      // a PETSc option: skip its value if it has one (a following non-option word)
      if (a + 1 < argc && argv[a + 1][0] != '-') ++a;
    } else if (cl.deck.empty()) {
      cl.deck = s;
    } else {
      throw InputError("unexpected argument '" + s + "' (the deck is '" + cl.deck + "')");
    }
  }
  if (cl.deck.empty())
    throw InputError("no deck given (usage: linkfem DECK [-o OUTDIR] [--plugin LIB]... [PETSc options])");
  return cl;
}

/// -linkfem_partition metis|ptscotch|contiguous (default metis).
PartitionMethod partition_method_from_options() {
  char value[64] = "metis";
  PetscBool set = PETSC_FALSE;
  PetscOptionsGetString(nullptr, nullptr, "-linkfem_partition", value, sizeof value, &set);
  const std::string v = value;
  if (v == "metis") return PartitionMethod::Metis;
  if (v == "contiguous") return PartitionMethod::Contiguous;
  if (v == "ptscotch") return PartitionMethod::PTScotch;
  throw InputError("-linkfem_partition expects 'metis', 'ptscotch' or 'contiguous', got '" + v + "'");
}

int run(int argc, char** argv, bool root) {
  const double t_start = MPI_Wtime();
  const CommandLine cl = parse_command_line(argc, argv);
  Deck deck;
  deck.path = cl.deck;
  deck.text = read_file_collective(cl.deck, SourceLoc{}, cl.max_input_bytes, PETSC_COMM_WORLD);
  deck.records = tokenize_deck(deck.text, deck.path);
  // Only rank 0 reads (or generates) the packing; build_model deals it out.
  const auto reader = [&](const std::string& path, const SourceLoc& where) {
    return read_file_collective(path, where, cl.max_input_bytes, PETSC_COMM_SELF);
  };
  // Relative to the working directory, then LINKFEM_PLUGIN_PATH.
  for (const auto& p : cl.plugins) find_and_load_plugin(p, "", SourceLoc{});
  ModelInput input;
  agree_on_input_errors(PETSC_COMM_WORLD, [&] { input = read_model_input(deck, reader, root); });
  const AnalysisFactory* analysis = AnalysisRegistry::instance().find(input.analysis);
  if (!cl.restart.empty()) {
    if (input.analysis != "quasistatic")
      throw InputError("--restart continues a quasistatic analysis; this deck runs '" + input.analysis + "'");
    // The analysis reads it from the options database (like every -linkfem_ option).
    PetscOptionsSetValue(nullptr, "-linkfem_restart", cl.restart.c_str());
  }
  auto runner = analysis->prepare(input);  // validates the analysis' own records
  const double t_read = MPI_Wtime();

  Model model;  // an analysis that makes its own models gets an empty one
  model.comm = PETSC_COMM_WORLD;
  if (analysis->builds_model) model = build_model(input, PETSC_COMM_WORLD, partition_method_from_options());
  input.packing.x = {};  // the model holds what each rank needs
  input.packing.r = {};
  const double t_model = MPI_Wtime();

  RunContext ctx{model, input, cl.output_dir.empty() ? input.output_dir : cl.output_dir, root, {}, {}};
  ctx.timings["read_input"] = t_read - t_start;
  ctx.timings["model_setup"] = t_model - t_read;
  const PeakMemory setup_memory = peak_memory(PETSC_COMM_WORLD);
  ctx.memory["setup_peak_rss_max_rank"] = setup_memory.max_rank_mb;
  ctx.memory["setup_peak_rss_sum"] = setup_memory.sum_mb;
  if (root) {
    std::error_code ec;
    std::filesystem::create_directories(ctx.output_dir, ec);
    if (ec) throw InputError("cannot create output folder '" + ctx.output_dir + "': " + ec.message());
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  return runner->run(ctx);
}

}  // namespace

int run_deck_command(int argc, char** argv) {
  static const char help[] =
      "linkfem DECK [-o OUTDIR] [--plugin LIB] [--max-input-mb N] [--restart FILE.h5] [PETSc options]\n";
  return run_under_petsc(argc, argv, help, [&](int rank) { return run(argc, argv, rank == 0); });
}

}  // namespace linkfem
