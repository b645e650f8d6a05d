// `linkfem pack`: make a jammed periodic packing and write it in the packing
// format (src/packing/packing_io.hpp). Summary on stdout (JSON with --json),
// progress on stderr.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/command_line.hpp"
#include "app/commands.hpp"
#include "packing/generator.hpp"
#include "packing/packing_io.hpp"
#include "packing/size_distribution.hpp"
#include "util/bounded_read.hpp"
#include "util/error.hpp"
#include "util/memory_usage.hpp"
#include "util/progress_line.hpp"

namespace linkfem {
namespace {

double to_double(const std::string& opt, const char* s) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw InputError("pack: " + opt + " expects a number, found '" + s + "'");
  return v;
}

long long to_integer(const std::string& opt, const char* s) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s, &end, 10);
  if (end == s || *end != '\0' || errno == ERANGE)
    throw InputError("pack: " + opt + " expects an integer, found '" + s + "'");
  return v;
}

/// The packing's file can be written: checked before the packing is made
/// (minutes at large N), by creating the temporary file write_packing uses.
void check_output_file(const std::string& out) {
  std::error_code ec;
  if (std::filesystem::is_directory(out, ec))
    throw InputError("pack: --out '" + out + "' is a folder, expected the name of the packing file to write");
  const std::string tmp = out + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) throw InputError("pack: cannot write --out '" + out + "': " + std::strerror(errno));
  std::fclose(f);
  std::remove(tmp.c_str());
}

/// Bytes per particle at the generator's peak (positions, radii, FIRE's
/// velocities and forces, the cell and neighbour lists), the measured peak
/// rounded up (bench/RESULTS.md, "Packing generator: memory").
constexpr double kPackBytesPerParticle = 500;

/// Refuse a packing that cannot fit in memory before allocating it (a
/// std::bad_alloc deep in the generator says neither why nor how much).
void check_memory(std::int64_t n) {
  const double need = kPackBytesPerParticle * double(n), have = available_memory_bytes();
  if (need > have) {
    char b[256];
    std::snprintf(b, sizeof b,
                  "pack: --n %lld needs about %.3g GB of memory (%.0f bytes per particle), more than the %.3g GB "
                  "available on this machine",
                  static_cast<long long>(n), need / 1e9, kPackBytesPerParticle, have / 1e9);
    throw InputError(b);
  }
}

struct PackArgs {
  GeneratorOptions opt;
  std::string out;
  bool json = false, quiet = false, have_n = false, have_seed = false, have_radius = false;
};

/// Bytes read at most from a sieve table (far above any real one).
constexpr size_t kMaxSieveTableBytes = size_t(16) << 20;

CommandSpec pack_spec(PackArgs& a) {
  const GeneratorOptions d;
  auto real = [](const char* name, double& x) {
    return [name, &x](const std::string& v) { x = to_double(name, v.c_str()); };
  };
  return {"pack",
          "linkfem pack --n N --seed S [--radius R] --out FILE [options]",
          "Make a jammed periodic packing (docs/packing.md): summary on stdout, progress on stderr.",
          {{"--n", "N", "required", "number of particles (>= 16)",
            [&a](const std::string& v) { a.opt.n = to_integer("--n", v.c_str()), a.have_n = true; }},
           {"--seed", "S", "required", "random seed (integer >= 0); same seed, same N: same file",
            [&a](const std::string& v) {
              const long long sd = to_integer("--seed", v.c_str());
              if (sd < 0) throw InputError("pack: --seed must be >= 0");
              a.opt.seed = static_cast<std::uint64_t>(sd), a.have_seed = true;
            }},
           {"--radius", "R", default_number(d.radius), "particle radius (length)",
            [&a](const std::string& v) { a.opt.radius = to_double("--radius", v.c_str()), a.have_radius = true; }},
           {"--radii", "DIST", "equal",
            "size distribution: 'uniform RMIN RMAX', 'lognormal MEDIAN SIGMA' (radii), 'fuller DMIN DMAX [Q]' "
            "(diameters, Q 0.5), 'sieve FILE' (lines 'size passing', by volume); docs/packing.md",
            [&a](const std::string& v) {
              a.opt.radii = parse_radii_spec(v, "pack: --radii");
              if (a.opt.radii.kind == SizeDistribution::Kind::sieve) {
                const std::string path = a.opt.radii.sieve_file;
                parse_sieve_table(read_bounded(path, kMaxSieveTableBytes, SourceLoc{"pack: --radii sieve", 0, 0}),
                                  path, a.opt.radii);
                check_size_distribution(a.opt.radii, "pack: --radii");
              }
            }},
           {"--out", "FILE", "required", "packing file to write ('# cell C C C', then 'x y z r')",
            [&a](const std::string& v) { a.out = v; }},
           {"--polydispersity", "P", default_number(d.polydispersity), "radii uniform in R(1 +- P), 0 <= P <= 0.3",
            real("--polydispersity", a.opt.polydispersity)},
           {"--overlap-target", "X", default_number(d.overlap_target), "stop at mean overlap/R below X",
            real("--overlap-target", a.opt.overlap_target)},
           {"--max-overlap", "X", default_number(d.max_overlap), "clean-up: largest overlap/R in the file",
            real("--max-overlap", a.opt.max_overlap)},
           {"--phi-start", "X", default_number(d.phi_start), "packing fraction of the random start",
            real("--phi-start", a.opt.phi_start)},
           {"--force-tol", "X", default_number(d.force_tol), "FIRE: rms force / mean contact force at the end",
            real("--force-tol", a.opt.force_tol)},
           {"--max-iterations", "K", default_number(double(d.max_final_iterations)),
            "FIRE iterations of the final relaxation (>= 1)",
            [&a](const std::string& v) {
              a.opt.max_final_iterations = to_integer("--max-iterations", v.c_str());
              if (a.opt.max_final_iterations < 1) throw InputError("pack: --max-iterations must be >= 1");
            }},
           {"--threads", "T", "all", "threads, 0 to 1024 (0: all); the result does not depend on it",
            [&a](const std::string& v) {
              const long long t = to_integer("--threads", v.c_str());
              if (t < 0 || t > 1024) throw InputError("pack: --threads must be in [0, 1024]");
              a.opt.threads = static_cast<int>(t);
            }},
           {"--json", "", "", "print the report as JSON", [&a](const std::string&) { a.json = true; }},
           {"--quiet", "", "", "no progress lines on stderr", [&a](const std::string&) { a.quiet = true; }}},
          ""};
}

}  // namespace

int pack_command(int argc, char** argv) {
  try {
    PackArgs args;
    if (!parse_command_line(pack_spec(args), argc, argv)) return 0;
    GeneratorOptions& opt = args.opt;
    const std::string& out = args.out;
    const bool json = args.json, quiet = args.quiet, have_n = args.have_n, have_seed = args.have_seed;
    if (!have_n) throw InputError("pack: --n N is required");
    if (!have_seed) throw InputError("pack: --seed S is required");
    if (out.empty()) throw InputError("pack: --out FILE is required");
    if (!opt.radii.equal() && args.have_radius)
      throw InputError("pack: --radius and --radii exclude each other (the distribution gives the radii)");
    if (!opt.radii.equal() && opt.polydispersity != 0)
      throw InputError("pack: --polydispersity and --radii exclude each other (the distribution gives the radii)");
    check_output_file(out);
    check_memory(opt.n);
    // The generator's stages have no known length: the line says where it is and how long it has run.
    ProgressLine progress(stderr);
    opt.progress_interval = 0.1;  // the live line's refresh; ProgressLine spaces out a log's lines
    if (!quiet) opt.progress = [&](const std::string& line) { progress.report({line}); };
    GeneratorReport rep;
    const Packing p = generate_packing(opt, &rep);
    progress.finish();
    write_packing(out, p);
    if (json)
      std::fputs(report_to_json(rep).c_str(), stdout);
    else
      std::printf("%s  written to %s\n", report_summary(rep).c_str(), out.c_str());
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "linkfem: error: %s\n(linkfem pack --help lists the options)\n", e.what());
    return 1;
  }
}

CommandText pack_command_text() {
  PackArgs args;
  return describe(pack_spec(args));
}

}  // namespace linkfem
