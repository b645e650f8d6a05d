// `linkfem sweep`: the micro–macro study (src/analysis/sweep.hpp) from the
// command line. Rows go to the CSV as they are computed; progress on stderr.
#include <petscsys.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/sweep.hpp"
#include "analysis/sweep_args.hpp"
#include "app/command_line.hpp"
#include "app/commands.hpp"
#include "app/linkfem_options.hpp"
#include "app/petsc_main.hpp"
#include "util/error.hpp"
#include "util/progress_line.hpp"
#include "util/linkfem_option.hpp"

namespace linkfem {

namespace {

struct SweepCommandLine {
  SweepOptions opt;
  bool quiet = false, have_cache = false;
};

CommandSpec sweep_spec(SweepCommandLine& cl) {
  auto& o = cl.opt;
  const SweepOptions d;
  return {"sweep",
          "linkfem sweep --n N1,N2,... --seeds S1,S2,... --ratio R1,... --ksr A1,... --out FILE.csv [options]",
          "The micro-macro study: one homogenization per (packing, I_R, k_S/k_N), one CSV row each "
          "(docs/homogenization.md).",
          {{"--n", "LIST", "", "particle counts of the generated packings (each >= 16)",
            [&o](const std::string& v) {
              o.n = parse_integer_list("--n", v);
              for (auto n : o.n)
                if (n < 16) throw InputError("sweep: --n values must be >= 16 (the generator's minimum)");
            }},
           {"--seeds", "LIST", "", "generator seeds (e.g. 1,2,3 or 1-5)",
            [&o](const std::string& v) {
              for (auto k : parse_integer_list("--seeds", v)) o.seeds.push_back(std::uint64_t(k));
            }},
           {"--packings", "LIST", "", "instead of --n/--seeds: packing files (seed column = 1-based index)",
            [&o](const std::string& v) {
              for (auto& f : parse_word_list("--packings", v)) o.packing_files.push_back(f);
            }},
           {"--ratio", "LIST", "required", "interaction ratios I_R (links where L <= 2 I_R R)",
            [&o](const std::string& v) { o.ratios = parse_double_list("--ratio", v); }},
           {"--ksr", "LIST", "required", "k_S/k_N values",
            [&o](const std::string& v) { o.ksr = parse_double_list("--ksr", v); }},
           {"--kn", "X", default_number(d.kn), "k_N (stresses and E come out in its unit)",
            [&o](const std::string& v) { o.kn = parse_double("--kn", v); }},
           {"--radius", "R", default_number(d.radius), "particle radius of generated packings (> 0)",
            [&o](const std::string& v) {
              o.radius = parse_double("--radius", v);
              if (!(o.radius > 0)) throw InputError("sweep: --radius must be > 0");
            }},
           {"--out", "FILE", "required", "CSV, one row per run (re-run with the same arguments to resume)",
            [&o](const std::string& v) { o.csv = v; }},
           {"--cache", "DIR", "FILE's folder/packings", "keep generated packings here",
            [&cl](const std::string& v) { cl.opt.cache_dir = v, cl.have_cache = true; }},
           {"--threads", "T", "all", "packing generator threads",
            [&o](const std::string& v) { o.threads = int(parse_integer("--threads", v)); }},
           {"--count-modes", "", "", "count zero-energy modes in every run (slow)",
            [&o](const std::string&) { o.count_modes = true; }},
           {"--quiet", "", "", "no progress lines", [&cl](const std::string&) { cl.quiet = true; }}},
          linkfem_option_help(opts::sweep_reuse.name) +
              "PETSc options (-ksp_type, -pc_type, ...) are passed on.\n"
              "The same sweep from a deck: 'Analysis sweep' (see inputs/sweep_demo.in).\n",
          [](const std::string&, const std::string*) {}};  // read by PETSc from its options database
}

SweepCommandLine parse(int argc, char** argv) {
  SweepCommandLine cl;
  auto& o = cl.opt;
  parse_command_line(sweep_spec(cl), argc, argv);
  if (o.csv.empty()) throw InputError("sweep: --out FILE.csv is required");
  if (o.packing_files.empty() && (o.n.empty() || o.seeds.empty()))
    throw InputError("sweep: give --n and --seeds (or --packings)");
  if (o.ratios.empty()) throw InputError("sweep: --ratio LIST is required");
  if (o.ksr.empty()) throw InputError("sweep: --ksr LIST is required");
  if (!cl.have_cache) o.cache_dir = default_cache_dir(o.csv);
  return cl;
}

}  // namespace

int sweep_command(int argc, char** argv) {
  static const char help[] = "linkfem sweep (see --help)\n";
  for (int a = 1; a < argc; ++a)
    if (std::string(argv[a]) == "--help" || std::string(argv[a]) == "-h") {
      std::fputs(sweep_command_text().help.c_str(), stdout);
      return 0;
    }
  return run_under_petsc(argc, argv, help, [&](int rank) {
    SweepCommandLine cl = parse(argc, argv);
    apply_sweep_petsc_options(cl.opt);
    ProgressLine progress(stderr);
    if (!cl.quiet) {
      cl.opt.progress = [&](const ProgressState& s) { progress.report(s); };
      cl.opt.notice = [&](const std::string& s) { progress.message(s); };
    }
    const SweepSummary s = run_sweep(cl.opt, PETSC_COMM_WORLD);
    progress.finish();
    if (rank == 0) std::printf("%s\n", sweep_summary_line(s, cl.opt.csv).c_str());
    return 0;
  });
}

CommandText sweep_command_text() {
  SweepCommandLine cl;
  return describe(sweep_spec(cl));
}

}  // namespace linkfem
