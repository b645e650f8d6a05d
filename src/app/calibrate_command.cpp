// `linkfem calibrate`: k_N and k_S for a target E and ν (src/analysis/calibrate.hpp).
// A readable report on stdout, or one JSON object with --json; progress on stderr.
#include <petscsys.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/calibrate.hpp"
#include "analysis/sweep_args.hpp"
#include "app/command_line.hpp"
#include "app/commands.hpp"
#include "app/petsc_main.hpp"
#include "output/json.hpp"
#include "util/error.hpp"
#include "util/progress_line.hpp"
#include "util/linkfem_option.hpp"

namespace linkfem {

namespace {

struct CalibrateCommandLine {
  CalibrateOptions o;
  bool json = false, quiet = false, have_E = false, have_nu = false, have_ratio = false;
};

CommandSpec calibrate_spec(CalibrateCommandLine& cl) {
  auto& o = cl.o;
  const CalibrateOptions d;
  return {"calibrate",
          "linkfem calibrate --E E --nu NU (--ratio I_R | --geometry power) [--n N] [--seeds K] [options]",
          "k_N and k_S that give a target E and nu (docs/homogenization.md, \"Calibration\").",
          {{"--E", "E", "required", "target Young's modulus (k_N and k_S come out in its unit)",
            [&cl](const std::string& v) { cl.o.E = parse_double("--E", v), cl.have_E = true; }},
           {"--nu", "NU", "required", "target Poisson's ratio",
            [&cl](const std::string& v) { cl.o.nu = parse_double("--nu", v), cl.have_nu = true; }},
           {"--ratio", "I_R", "required with sphere", "interaction ratio (links where L <= 2 I_R R)",
            [&cl](const std::string& v) { cl.o.ratio = parse_double("--ratio", v), cl.have_ratio = true; }},
           {"--geometry", "G", "sphere",
            "facets: sphere (links where L <= 2 I_R R) or power (the faces of the power diagram; no --ratio)",
            [&o](const std::string& v) { o.geometry = v; }},
           {"--n", "N", default_number(double(d.n)), "particles per packing",
            [&o](const std::string& v) { o.n = parse_integer("--n", v); }},
           {"--seeds", "K", default_number(d.seeds), "packings averaged, seeds S..S+K-1; the next seed checks the result",
            [&o](const std::string& v) { o.seeds = int(parse_integer("--seeds", v)); }},
           {"--first-seed", "S", default_number(double(d.first_seed)), "first seed",
            [&o](const std::string& v) { o.first_seed = std::uint64_t(parse_integer("--first-seed", v)); }},
           {"--cache", "DIR", "none", "keep generated packings here",
            [&o](const std::string& v) { o.cache_dir = v; }},
           {"--packings", "LIST", "", "instead of generating: calibrate on these files (K = their number)",
            [&o](const std::string& v) {
              o.packing_files = parse_word_list("--packings", v);
              o.seeds = int(o.packing_files.size());
            }},
           {"--check-packing", "F", "", "with --packings: the packing of the final check",
            [&o](const std::string& v) { o.check_packing = v; }},
           {"--threads", "T", "all", "packing generator threads",
            [&o](const std::string& v) { o.threads = int(parse_integer("--threads", v)); }},
           {"--tol", "X", default_number(d.nu_tol), "|nu - target| at the root",
            [&o](const std::string& v) { o.nu_tol = parse_double("--tol", v); }},
           {"--json", "", "", "one JSON object on stdout", [&cl](const std::string&) { cl.json = true; }},
           {"--quiet", "", "", "no progress lines", [&cl](const std::string&) { cl.quiet = true; }}},
          "PETSc options (-ksp_type, -pc_type, ...) are passed on.\n"
          "exit status: 0 calibrated; 1 bad input or a target the model cannot reach (the message says why)\n",
          [](const std::string&, const std::string*) {}};  // read by PETSc from its options database
}

void print_json(const CalibrateOptions& o, const CalibrationResult& r) {
  JsonWriter j;
  j.begin_object();
  j.value("ok", r.reachable);
  j.begin_object("target").value("E", o.E).value("nu", o.nu).end_object();
  j.value("geometry", o.geometry);
  if (o.geometry == "sphere") j.value("ratio", o.ratio);
  j.value("n", long(o.n)).value("seeds", long(o.seeds));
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
  const std::string links = o.geometry == "power" ? std::string("geometry power") : "I_R = " + default_number(o.ratio);
  std::printf("LinkFEM %s - calibration of k_N, k_S (%s, N = %lld, %d seeds)\n", LINKFEM_VERSION, links.c_str(),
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
      std::fputs(calibrate_command_text().help.c_str(), stdout);
      return 0;
    }
  static const char help[] = "linkfem calibrate (see --help)\n";
  CalibrateCommandLine cl;
  // --json is known before the parse, so that a parse error is reported as JSON too.
  for (int a = 1; a < argc; ++a) cl.json = cl.json || std::string(argv[a]) == "--json";
  const auto json_error = [&](const InputError& e) {
    if (cl.json) std::printf("{\"ok\": false, \"error\": %s}\n", json_quote(e.what()).c_str());
  };
  return run_under_petsc(argc, argv, help, [&](int rank) {
    parse_command_line(calibrate_spec(cl), argc, argv);
    CalibrateOptions& o = cl.o;
    const bool json = cl.json, quiet = cl.quiet;
    if (o.geometry == "power" && cl.have_ratio)
      throw InputError("calibrate: --ratio does not apply to --geometry power (the links are the power diagram's faces)");
    if (!cl.have_E || !cl.have_nu || (!cl.have_ratio && o.geometry != "power"))
      throw InputError("calibrate: --E, --nu and --ratio (or --geometry power) are required");
    PetscBool set = PETSC_FALSE;
    PetscOptionsHasName(nullptr, nullptr, opts::count_modes.name, &set);
    if (!set) PetscOptionsSetValue(nullptr, opts::count_modes.name, "false");
    // A root search has no known length: the line says which evaluation it is at and how long it has run.
    ProgressLine progress(stderr);
    if (!quiet) o.progress = [&](const std::string& s) { progress.report({s}); };
    const CalibrationResult r = calibrate(o, PETSC_COMM_WORLD);
    progress.finish();
    if (rank == 0) {
      if (json) print_json(o, r);
      else if (r.reachable) print_text(o, r);
      if (!r.reachable) std::fprintf(stderr, "linkfem: calibrate: %s\n", r.message.c_str());
    }
    return r.reachable ? 0 : 1;
  }, json_error);
}

CommandText calibrate_command_text() {
  CalibrateCommandLine cl;
  return describe(calibrate_spec(cl));
}

}  // namespace linkfem
