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

#include "app/commands.hpp"
#include "packing/generator.hpp"
#include "packing/packing_io.hpp"
#include "util/error.hpp"
#include "util/memory_usage.hpp"
#include "util/progress_line.hpp"

namespace linkfem {
namespace {

const char* kPackUsage =
    "usage: linkfem pack --n N --seed S [--radius R] --out FILE [options]\n"
    "  --n N                 number of particles (>= 16)\n"
    "  --seed S              random seed (integer >= 0); same seed, same N: same file\n"
    "  --radius R            particle radius (default 1)\n"
    "  --out FILE            packing file to write ('# cell C C C', then 'x y z r')\n"
    "  --polydispersity P    radii uniform in R(1 +- P), 0 <= P <= 0.3 (default 0)\n"
    "  --overlap-target X    stop at mean overlap/R below X (default 3e-4)\n"
    "  --max-overlap X       clean-up: largest overlap/R in the file (default 1e-3)\n"
    "  --phi-start X         packing fraction of the random start (default 0.70)\n"
    "  --force-tol X         FIRE: rms force / mean contact force at the end (default 1e-3)\n"
    "  --max-iterations K    FIRE iterations of the final relaxation (default 3000)\n"
    "  --threads T           threads (default: all; the result does not depend on it)\n"
    "  --json                print the report as JSON\n"
    "  --quiet               no progress lines on stderr\n";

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

/// Bytes per particle at the generator's peak: the peak RSS of `linkfem pack`
/// grew from 40 MB at N = 2·10⁴ to 67 MB at N = 8·10⁴, ~450 bytes per
/// particle above the program's own ~31 MB (positions, radii, FIRE's
/// velocities and forces, the cell and neighbour lists); rounded up.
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

}  // namespace

int pack_command(int argc, char** argv) {
  try {
    GeneratorOptions opt;
    std::string out;
    bool json = false, quiet = false, have_n = false, have_seed = false;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--help" || a == "-h") {
        std::fputs(kPackUsage, stdout);
        return 0;
      }
      if (a == "--json") { json = true; continue; }
      if (a == "--quiet") { quiet = true; continue; }
      static const char* with_value[] = {"--n", "--seed", "--radius", "--out", "--polydispersity",
                                         "--overlap-target", "--max-overlap", "--phi-start",
                                         "--threads", "--force-tol",
                                         "--max-iterations"};
      bool known = false;
      for (const char* w : with_value) known = known || a == w;
      if (!known) {
        std::vector<std::string> names(std::begin(with_value), std::end(with_value));
        names.push_back("--json");
        names.push_back("--quiet");
        throw InputError("pack: unknown argument '" + a + "'" + did_you_mean(a, names));
      }
      if (i + 1 >= argc) throw InputError("pack: " + a + " needs a value");
      const char* v = argv[++i];
      if (a == "--n") {
        opt.n = to_integer(a, v);
        have_n = true;
      } else if (a == "--seed") {
        const long long sd = to_integer(a, v);
        if (sd < 0) throw InputError("pack: --seed must be >= 0");
        opt.seed = static_cast<std::uint64_t>(sd);
        have_seed = true;
      } else if (a == "--radius") {
        opt.radius = to_double(a, v);
      } else if (a == "--out") {
        out = v;
      } else if (a == "--polydispersity") {
        opt.polydispersity = to_double(a, v);
      } else if (a == "--overlap-target") {
        opt.overlap_target = to_double(a, v);
      } else if (a == "--max-overlap") {
        opt.max_overlap = to_double(a, v);
      } else if (a == "--phi-start") {
        opt.phi_start = to_double(a, v);
      } else if (a == "--max-iterations") {
        opt.max_final_iterations = to_integer(a, v);
        if (opt.max_final_iterations < 1) throw InputError("pack: --max-iterations must be >= 1");
      } else if (a == "--force-tol") {
        opt.force_tol = to_double(a, v);
      } else if (a == "--threads") {
        const long long t = to_integer(a, v);
        if (t < 0 || t > 1024) throw InputError("pack: --threads must be in [0, 1024]");
        opt.threads = static_cast<int>(t);
      }
    }
    if (!have_n) throw InputError("pack: --n N is required");
    if (!have_seed) throw InputError("pack: --seed S is required");
    if (out.empty()) throw InputError("pack: --out FILE is required");
    check_output_file(out);
    check_memory(opt.n);
    // One live line on a terminal; every line the generator spaces out otherwise.
    ProgressLine progress(stderr, 0.0);
    if (!quiet) opt.progress = [&](const std::string& line) { progress.update(line); };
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

const char* pack_usage() { return kPackUsage; }

}  // namespace linkfem
