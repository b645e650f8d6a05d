// `linkfem DECK [options] [PETSc options]`: read the deck, claim the output folder, build the
// model and run its analysis (the flags: deck_spec below).
#include <petscsys.h>

#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/collective_io.hpp"
#include "app/command_line.hpp"
#include "app/commands.hpp"
#include "app/output_folder.hpp"
#include "app/petsc_main.hpp"
#include "deck/record.hpp"
#include "model/build_model.hpp"
#include "model/model_input.hpp"
#include "registry/analysis_registry.hpp"
#include "registry/plugin_loader.hpp"
#include "util/collective_error.hpp"
#include "util/memory_usage.hpp"
#include "util/shell_quote.hpp"
#include "util/linkfem_option.hpp"

namespace linkfem {

namespace {

struct CommandLine {
  std::string deck;
  std::string output_dir;  // overrides the deck's Output dir; relative to the working directory
  size_t max_input_bytes = size_t(256) << 20;
  std::vector<std::string> plugins;  // --plugin, loaded before the deck's own Plugin records
  std::string restart;               // --restart: a quasistatic checkpoint to continue from
  bool overwrite = false;            // --overwrite: replace an earlier run's files in the output folder
  std::vector<std::string> petsc;    // the options (and their values) left to PETSc
  std::string resume_command;        // this command without -o, --restart, --overwrite (shell-quoted)
};

/// The deck command's own flags; every other single-dash word goes to PETSc
/// (-linkfem_* ones are checked in check_linkfem_options). The resume command
/// repeats what a restart needs again: the deck, --plugin, --max-input-mb and the
/// PETSc options, but not -o, --restart, --overwrite or -linkfem_stop_after_step
/// (a restart goes past the step a test stopped at).
CommandSpec deck_spec(CommandLine& cl) {
  const CommandLine d;
  auto resume = [&cl](const std::string& w) { cl.resume_command += " " + shell_quoted(w); };
  return {"",
          "linkfem DECK [-o OUTDIR] [--plugin LIB]... [--max-input-mb N] [--restart FILE.h5] [--overwrite] "
          "[PETSc options]",
          "Run the analysis a deck describes; the run prints its output folder first.",
          {{"-o", "OUTDIR", "the deck's `Output dir`", "output folder, relative to the working directory",
            [&cl](const std::string& v) { cl.output_dir = v; }, "--output"},
           {"--plugin", "LIB", "",
            "load a material plug-in (relative to the working directory, then LINKFEM_PLUGIN_PATH, "
            "':'-separated), before the deck's own Plugin records; repeatable",
            [&cl, resume](const std::string& v) { cl.plugins.push_back(v), resume("--plugin"), resume(v); }},
           {"--max-input-mb", "N", default_number(double(d.max_input_bytes >> 20)),
            "largest deck or packing file read, in MiB",
            [&cl, resume](const std::string& v) {
              char* end = nullptr;
              const double mb = std::strtod(v.c_str(), &end);
              if (*end || !(mb > 0) || !(mb < 1e12))
                throw InputError("--max-input-mb expects a positive number, got '" + v + "'");
              cl.max_input_bytes = size_t(mb * 1024 * 1024);
              resume("--max-input-mb"), resume(v);
            }},
           {"--restart", "FILE.h5", "",
            "continue a quasistatic run from its checkpoint.h5, in the checkpoint's folder (docs/hdf5.md)",
            [&cl](const std::string& v) { cl.restart = v; }},
           {"--overwrite", "", "off",
            "replace an earlier run's files in the output folder (without it such a folder is refused)",
            [&cl](const std::string&) { cl.overwrite = true; }}},
          "Every PETSc option (-ksp_, -pc_, -snes_, -log_view, ...) and LinkFEM's -linkfem_* options\n"
          "(docs/deck-reference.md) pass through to PETSc's options database.\n",
          [&cl, resume](const std::string& option, const std::string* value) {
            const bool repeat = option != opts::stop_after_step.name;
            cl.petsc.push_back(option);
            if (repeat) resume(option);
            if (value) {
              cl.petsc.push_back(*value);
              if (repeat) resume(*value);
            }
          },
          [&cl, resume](const std::string& word) {
            if (!cl.deck.empty())
              throw InputError("unexpected argument '" + word + "' (the deck is '" + cl.deck + "')");
            cl.deck = word;
            resume(word);
          }};
}

/// The words PETSc gets: argv[0] and every option that is not LinkFEM's own
/// (with its value), so that PETSc neither reads -o nor reports it unused.
std::vector<char*> petsc_argv(int argc, char** argv) {
  CommandLine unused;
  const CommandSpec spec = deck_spec(unused);
  std::vector<char*> out{argv[0]};
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (const CommandFlag* f = find_flag(spec, s)) {
      if (!f->value.empty()) ++a;
    } else if (is_option_word(argv[a]) && s.rfind("--", 0) != 0) {
      out.push_back(argv[a]);
      if (a + 1 < argc && !is_option_word(argv[a + 1])) out.push_back(argv[++a]);
    }
  }
  out.push_back(nullptr);
  return out;
}

CommandLine read_command_line(int argc, char** argv) {
  CommandLine cl;
  cl.resume_command = shell_quoted(argv[0]);
  parse_command_line(deck_spec(cl), argc, argv);
  if (cl.deck.empty()) throw InputError("no deck given (usage: " + deck_spec(cl).synopsis + ")");
  return cl;
}

/// The options the user gave that nothing read, reported as PETSc's
/// -options_left does (a misspelt -ksp_typ is otherwise ignored silently).
void report_unused_options(const CommandLine& cl) {
  PetscBool own = PETSC_FALSE;
  PetscOptionsHasName(nullptr, nullptr, "-options_left", &own);
  if (own) return;  // PETSc reports them itself
  std::vector<std::string> left;
  for (size_t a = 0; a < cl.petsc.size(); ++a) {
    if (!is_option_word(cl.petsc[a].c_str())) continue;
    PetscBool used = PETSC_TRUE;
    PetscOptionsUsed(nullptr, cl.petsc[a].c_str() + 1, &used);
    if (!used) {
      const bool valued = a + 1 < cl.petsc.size() && !is_option_word(cl.petsc[a + 1].c_str());
      left.push_back("Option left: name:" + cl.petsc[a] + (valued ? " value: " + cl.petsc[a + 1] : " (no value)"));
    }
  }
  if (left.empty()) return;
  std::fprintf(stderr, "linkfem: warning: %zu option%s given but not used (misspelt, or not read by this run):\n",
               left.size(), left.size() == 1 ? " was" : "s were");
  for (const auto& l : left) std::fprintf(stderr, "  %s\n", l.c_str());
}

/// Where the run writes, and what it may do with what is there already.
struct OutputChoice {
  std::string dir;
  OutputFolder::Previous previous;
};

OutputChoice choose_output(const CommandLine& cl, const ModelInput& input, const AnalysisFactory& analysis,
                           bool root) {
  namespace fs = std::filesystem;
  const auto previous = cl.overwrite ? OutputFolder::Previous::Overwrite : OutputFolder::Previous::Refuse;
  if (cl.restart.empty()) {
    const std::string dir = cl.output_dir.empty() ? input.output_dir : cl.output_dir;
    return {dir, analysis.resumes_in_folder ? OutputFolder::Previous::Continue : previous};
  }
  // A restart goes on in its checkpoint's folder, whatever the deck's Output
  // dir says; into another folder only as a new run (refused where another run is).
  std::string home = fs::path(cl.restart).parent_path().string();
  if (home.empty()) home = ".";
  if (cl.output_dir.empty()) {
    if (root && fs::path(input.output_dir).lexically_normal() != fs::path(home).lexically_normal())
      std::printf("restart: writing into '%s', the folder of the checkpoint (the deck's Output dir is '%s')\n",
                  home.c_str(), input.output_dir.c_str());
    return {home, OutputFolder::Previous::Continue};
  }
  std::error_code ec;
  const bool same = fs::equivalent(cl.output_dir, home, ec) && !ec;
  return {cl.output_dir, same ? OutputFolder::Previous::Continue : previous};
}

/// The partitioner -linkfem_partition names (declared in util/linkfem_option.hpp).
PartitionMethod partition_method_from_options() {
  const std::string v = read_option(opts::partition);
  if (v == "metis") return PartitionMethod::Metis;
  if (v == "contiguous") return PartitionMethod::Contiguous;
  if (v == "ptscotch") return PartitionMethod::PTScotch;
  throw std::logic_error("-linkfem_partition: the word '" + v + "' is declared but has no partitioner");
}

int run(int argc, char** argv, bool root) {
  const double t_start = MPI_Wtime();
  const CommandLine cl = read_command_line(argc, argv);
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
    std::error_code ec;
    if (!std::filesystem::is_regular_file(cl.restart, ec))
      throw InputError("--restart: cannot open '" + cl.restart + "': " +
                       (std::filesystem::exists(cl.restart, ec) ? "not a file" : "No such file or directory"));
  }
  auto runner = analysis->prepare(input);  // validates the analysis' own records
  // The output folder is claimed (created, locked, found free of another
  // run) before the model is built: a folder that cannot be used stops the
  // run in a second, not after the work.
  const OutputChoice where = choose_output(cl, input, *analysis, root);
  const OutputFolder folder(where.dir, where.previous, PETSC_COMM_WORLD);
  if (root) {
    std::printf("Output folder: %s\n", folder.dir().c_str());
    std::fflush(stdout);
  }
  const double t_read = MPI_Wtime();

  Model model;  // an analysis that makes its own models gets an empty one
  model.comm = PETSC_COMM_WORLD;
  if (analysis->builds_model) model = build_model(input, PETSC_COMM_WORLD, partition_method_from_options());
  input.packing.x = {};  // the model holds what each rank needs
  input.packing.r = {};
  const double t_model = MPI_Wtime();

  RunContext ctx{model, input, folder.dir(), root, {}, {}, {cl.restart, cl.resume_command}};
  ctx.timings["read_input"] = t_read - t_start;
  ctx.timings["model_setup"] = t_model - t_read;
  const PeakMemory setup_memory = peak_memory(PETSC_COMM_WORLD);
  ctx.memory["setup_peak_rss_max_rank"] = setup_memory.max_rank_mb;
  ctx.memory["setup_peak_rss_sum"] = setup_memory.sum_mb;
  MPI_Barrier(PETSC_COMM_WORLD);
  const int code = runner->run(ctx);
  if (root) report_unused_options(cl);
  return code;
}

}  // namespace

int run_deck_command(int argc, char** argv) {
  static const std::string help = deck_command_text().help;
  for (int a = 1; a < argc; ++a)
    if (std::string(argv[a]) == "--help" || std::string(argv[a]) == "-h") {
      std::fputs(help.c_str(), stdout);
      return 0;
    }
  // PETSc sees only the options that are not LinkFEM's own.
  std::vector<char*> petsc = petsc_argv(argc, argv);
  return run_under_petsc(int(petsc.size()) - 1, petsc.data(), help.c_str(),
                         [&](int rank) { return run(argc, argv, rank == 0); });
}

CommandText deck_command_text() {
  CommandLine cl;
  return describe(deck_spec(cl));
}

}  // namespace linkfem
