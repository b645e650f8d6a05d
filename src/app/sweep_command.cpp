// `linkfem sweep`: the micro–macro study (src/analysis/sweep.hpp) from the
// command line. Rows go to the CSV as they are computed; progress on stderr.
#include <petscsys.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/sweep.hpp"
#include "analysis/sweep_args.hpp"
#include "app/commands.hpp"
#include "app/petsc_main.hpp"
#include "util/error.hpp"
#include "util/progress_line.hpp"

namespace linkfem {

namespace {

const char* kSweepUsage =
    "usage: linkfem sweep --n N1,N2,... --seeds S1,S2,... --ratio R1,... --ksr A1,... --out FILE.csv [options]\n"
    "  --n LIST          particle counts of the generated packings\n"
    "  --seeds LIST      generator seeds (e.g. 1,2,3 or 1-5)\n"
    "  --packings LIST   instead of --n/--seeds: packing files (seed column = 1-based index)\n"
    "  --ratio LIST      interaction ratios I_R (links where L <= 2 I_R R)\n"
    "  --ksr LIST        k_S/k_N values\n"
    "  --kn X            k_N (default 1: stresses and E in units of k_N)\n"
    "  --radius R        particle radius of generated packings (default 1)\n"
    "  --out FILE        CSV, one row per run (re-run with the same arguments to resume)\n"
    "  --cache DIR       keep generated packings here (default: FILE's folder/packings)\n"
    "  --threads T       packing generator threads (default: all)\n"
    "  --count-modes     count zero-energy modes in every run (slow; off by default)\n"
    "  --quiet           no progress lines\n"
    "  -linkfem_sweep_reuse 0   set up matrices and solver afresh for every k_S/k_N (default 1: reuse)\n"
    "  PETSc options (-ksp_type, -pc_type, ...) are passed on.\n"
    "  The same sweep from a deck: 'Analysis sweep' (see inputs/sweep_demo.in).\n";

struct SweepCommandLine {
  SweepOptions opt;
  bool quiet = false;
};

SweepCommandLine parse(int argc, char** argv) {
  SweepCommandLine cl;
  auto& o = cl.opt;
  bool have_cache = false;
  const std::vector<std::string> names = {"--n", "--seeds", "--packings", "--ratio", "--ksr", "--kn", "--radius",
                                          "--out", "--cache", "--threads", "--count-modes", "--quiet"};
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--count-modes") { o.count_modes = true; continue; }
    if (s == "--quiet") { cl.quiet = true; continue; }
    if (s.rfind("--", 0) != 0) {
      if (s.size() > 1 && s[0] == '-') {  // a PETSc option (and its value, if any)
        if (a + 1 < argc && argv[a + 1][0] != '-') ++a;
        continue;
      }
      throw InputError("sweep: unexpected argument '" + s + "'");
    }
    bool known = false;
    for (const auto& n : names) known = known || n == s;
    if (!known) throw InputError("sweep: unknown option '" + s + "'" + did_you_mean(s, names));
    if (a + 1 >= argc) throw InputError("sweep: " + s + " needs a value");
    const std::string v = argv[++a];
    if (s == "--n") {
      o.n = parse_integer_list(s, v);
      for (auto n : o.n)
        if (n < 16) throw InputError("sweep: --n values must be >= 16 (the generator's minimum)");
    } else if (s == "--seeds") {
      for (auto k : parse_integer_list(s, v)) o.seeds.push_back(std::uint64_t(k));
    } else if (s == "--packings") {
      std::string item;
      for (size_t p = 0; p <= v.size(); ++p) {
        if (p == v.size() || v[p] == ',') {
          if (!item.empty()) o.packing_files.push_back(item);
          item.clear();
        } else {
          item += v[p];
        }
      }
    } else if (s == "--ratio") {
      o.ratios = parse_double_list(s, v);
    } else if (s == "--ksr") {
      o.ksr = parse_double_list(s, v);
    } else if (s == "--kn") {
      o.kn = parse_double(s, v);
    } else if (s == "--radius") {
      o.radius = parse_double(s, v);
      if (!(o.radius > 0)) throw InputError("sweep: --radius must be > 0");
    } else if (s == "--out") {
      o.csv = v;
    } else if (s == "--cache") {
      o.cache_dir = v;
      have_cache = true;
    } else if (s == "--threads") {
      o.threads = int(parse_integer(s, v));
    }
  }
  if (o.csv.empty()) throw InputError("sweep: --out FILE.csv is required");
  if (o.packing_files.empty() && (o.n.empty() || o.seeds.empty()))
    throw InputError("sweep: give --n and --seeds (or --packings)");
  if (o.ratios.empty()) throw InputError("sweep: --ratio LIST is required");
  if (o.ksr.empty()) throw InputError("sweep: --ksr LIST is required");
  if (!have_cache) o.cache_dir = default_cache_dir(o.csv);
  return cl;
}

}  // namespace

int sweep_command(int argc, char** argv) {
  static const char help[] = "linkfem sweep (see --help)\n";
  for (int a = 1; a < argc; ++a)
    if (std::string(argv[a]) == "--help" || std::string(argv[a]) == "-h") {
      std::fputs(kSweepUsage, stdout);
      return 0;
    }
  return run_under_petsc(argc, argv, help, [&](int rank) {
    SweepCommandLine cl = parse(argc, argv);
    apply_sweep_petsc_options(cl.opt);
    ProgressLine progress(stderr, 0.0);  // live on a terminal, every line otherwise
    if (!cl.quiet) cl.opt.progress = [&](const std::string& s) { progress.update(s); };
    const SweepSummary s = run_sweep(cl.opt, PETSC_COMM_WORLD);
    progress.finish();
    if (rank == 0) std::printf("%s\n", sweep_summary_line(s, cl.opt.csv).c_str());
    return 0;
  });
}

const char* sweep_usage() { return kSweepUsage; }

}  // namespace linkfem
