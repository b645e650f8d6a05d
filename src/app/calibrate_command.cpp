// `linkfem calibrate`: k_N and k_S for a target E and ν (src/analysis/calibrate.hpp).
// A readable report on stdout, or one JSON object with --json; progress on stderr.
#include <petscsys.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/calibrate.hpp"
#include "analysis/sweep_args.hpp"
#include "app/commands.hpp"
#include "app/petsc_main.hpp"
#include "output/json.hpp"
#include "util/error.hpp"

namespace linkfem {

namespace {

const char* kCalibrateUsage =
    "usage: linkfem calibrate --E E --nu NU --ratio I_R [--n N] [--seeds K] [options]\n"
    "  --E E             target Young's modulus (k_N and k_S come out in its unit)\n"
    "  --nu NU           target Poisson's ratio\n"
    "  --ratio I_R       interaction ratio (links where L <= 2 I_R R)\n"
    "  --n N             particles per packing (default 400)\n"
    "  --seeds K         packings averaged, seeds 1..K (default 3); seed K+1 checks the result\n"
    "  --first-seed S    first seed (default 1)\n"
    "  --cache DIR       keep generated packings here (default: none)\n"
    "  --packings LIST   instead of generating: calibrate on these files (K = their number)\n"
    "  --check-packing F with --packings: the packing of the final check\n"
    "  --threads T       packing generator threads (default: all)\n"
    "  --tol X           |nu - target| at the root (default 1e-4)\n"
    "  --json            one JSON object on stdout\n"
    "  --quiet           no progress lines\n"
    "exit status: 0 calibrated; 1 bad input or a target the model cannot reach (the message says why)\n";

void print_json(const CalibrateOptions& o, const CalibrationResult& r) {
  JsonWriter j;
  j.begin_object();
  j.value("ok", r.reachable);
  j.begin_object("target").value("E", o.E).value("nu", o.nu).end_object();
  j.value("ratio", o.ratio).value("n", long(o.n)).value("seeds", long(o.seeds));
  j.value("first_seed", long(o.first_seed));
  if (r.reachable) {
    j.value("kn", r.kn).value("ks", r.ks).value("ks_over_kn", r.ksr).value("E_over_kn", r.E_over_kn);
    j.value("E", r.E).value("nu", r.nu).value("E_std", r.E_std).value("nu_std", r.nu_std);
    j.begin_object("check");
    j.value("seed", long(r.check.seed)).value("E", r.check.E).value("nu", r.check.nu);
    j.value("E_error", r.check.E_error).value("nu_error", r.check.nu_error);
    j.end_object();
  } else {
    j.value("error", r.message);
    j.value("nu_min", r.nu_min).value("nu_max", r.nu_max);
    if (r.suggested_ratio) j.value("suggested_ratio", *r.suggested_ratio);
  }
  j.value("evaluations", long(r.evaluations));
  j.end_object();
  std::printf("%s\n", j.str().c_str());
}

void print_text(const CalibrateOptions& o, const CalibrationResult& r) {
  std::printf("LinkFEM %s - calibration of k_N, k_S (I_R = %g, N = %lld, %d seeds)\n", LINKFEM_VERSION, o.ratio,
              (long long)r.n, o.seeds);
  std::printf("  target          E = %.6g, nu = %.6g\n", o.E, o.nu);
  std::printf("  k_S/k_N         %.6g  (%d values evaluated)\n", r.ksr, r.evaluations);
  std::printf("  k_N             %.6g\n  k_S             %.6g\n", r.kn, r.ks);
  std::printf("  predicted       E = %.6g +- %.3g, nu = %.5f +- %.5f (mean +- std over seeds)\n", r.E, r.E_std, r.nu,
              r.nu_std);
  std::printf("  check (%s) E = %.6g (%+.2f%%), nu = %.5f (%+.5f)\n", r.check.seed ? ("seed " + std::to_string(r.check.seed)).c_str() : o.check_packing.c_str(),
              r.check.E, 100 * r.check.E_error, r.check.nu, r.check.nu_error);
}

}  // namespace

int calibrate_command(int argc, char** argv) {
  for (int a = 1; a < argc; ++a)
    if (std::string(argv[a]) == "--help" || std::string(argv[a]) == "-h") {
      std::fputs(kCalibrateUsage, stdout);
      return 0;
    }
  static const char help[] = "linkfem calibrate (see --help)\n";
  bool json = false;
  const auto json_error = [&](const InputError& e) {
    if (json) std::printf("{\"ok\": false, \"error\": %s}\n", json_quote(e.what()).c_str());
  };
  return run_under_petsc(argc, argv, help, [&](int rank) {
    CalibrateOptions o;
    bool quiet = false, have_E = false, have_nu = false, have_ratio = false;
    const std::vector<std::string> names = {"--E", "--nu", "--ratio", "--n", "--seeds", "--first-seed", "--cache",
                                            "--threads", "--tol", "--json", "--quiet", "--packings",
                                            "--check-packing"};
    for (int a = 1; a < argc; ++a) {
      const std::string s = argv[a];
      if (s == "--json") { json = true; continue; }
      if (s == "--quiet") { quiet = true; continue; }
      if (s.rfind("--", 0) != 0) {
        if (s.size() > 1 && s[0] == '-') {  // a PETSc option (and its value, if any)
          if (a + 1 < argc && argv[a + 1][0] != '-') ++a;
          continue;
        }
        throw InputError("calibrate: unexpected argument '" + s + "'");
      }
      bool known = false;
      for (const auto& n : names) known = known || n == s;
      if (!known) throw InputError("calibrate: unknown option '" + s + "'" + did_you_mean(s, names));
      if (a + 1 >= argc) throw InputError("calibrate: " + s + " needs a value");
      const std::string v = argv[++a];
      if (s == "--E") o.E = parse_double(s, v), have_E = true;
      else if (s == "--nu") o.nu = parse_double(s, v), have_nu = true;
      else if (s == "--ratio") o.ratio = parse_double(s, v), have_ratio = true;
      else if (s == "--n") o.n = parse_integer(s, v);
      else if (s == "--seeds") o.seeds = int(parse_integer(s, v));
      else if (s == "--first-seed") o.first_seed = std::uint64_t(parse_integer(s, v));
      else if (s == "--cache") o.cache_dir = v;
      else if (s == "--threads") o.threads = int(parse_integer(s, v));
      else if (s == "--tol") o.nu_tol = parse_double(s, v);
      else if (s == "--check-packing") o.check_packing = v;
      else if (s == "--packings") {
        o.packing_files.clear();
        std::string item;
        for (size_t p = 0; p <= v.size(); ++p)
          if (p == v.size() || v[p] == ',') {
            if (!item.empty()) o.packing_files.push_back(item);
            item.clear();
          } else {
            item += v[p];
          }
        o.seeds = int(o.packing_files.size());
      }
    }
    if (!have_E || !have_nu || !have_ratio) throw InputError("calibrate: --E, --nu and --ratio are required");
    PetscBool set = PETSC_FALSE;
    PetscOptionsHasName(nullptr, nullptr, "-linkfem_count_modes", &set);
    if (!set) PetscOptionsSetValue(nullptr, "-linkfem_count_modes", "false");
    if (!quiet) o.progress = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };
    const CalibrationResult r = calibrate(o, PETSC_COMM_WORLD);
    if (rank == 0) {
      if (json) print_json(o, r);
      else if (r.reachable) print_text(o, r);
      if (!r.reachable) std::fprintf(stderr, "linkfem: calibrate: %s\n", r.message.c_str());
    }
    return r.reachable ? 0 : 1;
  }, json_error);
}

const char* calibrate_usage() { return kCalibrateUsage; }

}  // namespace linkfem
