#include "analysis/sweep.hpp"

#include <petscsys.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "analysis/homogenization.hpp"
#include "analysis/homogenization_operators.hpp"
#include "analysis/sweep_model.hpp"
#include "analysis/sweep_record.hpp"
#include "model/build_model.hpp"
#include "output/json.hpp"
#include "util/error.hpp"
#include "util/linkfem_option.hpp"

namespace linkfem {

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t k = 0; k < v.size(); ++k) s += (k ? "," : "") + v[k];
  return s;
}

/// Keys already in the CSV. A last line without its newline (a run killed while
/// writing) is cut off, so the file ends on a complete row.
std::vector<SweepKey> existing_rows(const std::string& csv, const std::vector<std::string>& header) {
  std::vector<SweepKey> keys;
  if (!std::filesystem::exists(csv)) return keys;
  std::string text;
  {
    std::ifstream in(csv, std::ios::binary);
    std::ostringstream o;
    o << in.rdbuf();
    text = o.str();
  }
  const size_t end = text.rfind('\n');
  if (end == std::string::npos) {
    std::filesystem::resize_file(csv, 0);
    return keys;
  }
  if (end + 1 != text.size()) {
    text.resize(end + 1);
    std::filesystem::resize_file(csv, end + 1);
  }
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  if (line != join(header))
    throw InputError("sweep: '" + csv + "' exists with other columns (written by another version?); "
                     "remove it or write to another --out");
  while (std::getline(lines, line))
    if (!line.empty()) keys.push_back(sweep_key_of_row(header, split_csv_line(line)));
  return keys;
}

bool contains(const std::vector<SweepKey>& keys, const SweepKey& k) {
  for (const auto& e : keys)
    if (e == k) return true;
  return false;
}

struct PackingJob {
  PackingSource src;
  std::int64_t n = 0;
  std::uint64_t seed = 0;
  std::string label;  ///< the CSV's packing column
};

}  // namespace

SweepSummary run_sweep(const SweepOptions& opt, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const bool root = rank == 0;
  auto say = [&](const std::string& s) {
    if (root && opt.notice) opt.notice(s);
  };
  if (opt.ratios.empty() || opt.ksr.empty()) throw InputError("sweep: give at least one I_R and one k_S/k_N");
  for (double r : opt.ratios)
    if (!(r >= 1.0)) throw InputError("sweep: interaction ratios must be >= 1, got " + json_number(r));
  for (double a : opt.ksr)
    if (!(a >= 0)) throw InputError("sweep: k_S/k_N values must be >= 0, got " + json_number(a));
  if (!(opt.kn > 0)) throw InputError("sweep: k_N must be > 0");

  std::vector<PackingJob> jobs;
  if (!opt.packing_files.empty()) {
    for (size_t k = 0; k < opt.packing_files.size(); ++k) {
      PackingJob j;
      j.src.file = opt.packing_files[k];
      j.seed = k + 1;
      j.label = opt.packing_files[k];
      jobs.push_back(j);
    }
  } else {
    if (opt.n.empty() || opt.seeds.empty()) throw InputError("sweep: give the particle counts and the seeds");
    for (auto n : opt.n)
      for (auto s : opt.seeds) {
        PackingJob j;
        j.src.n = n;
        j.src.seed = s;
        j.src.radius = opt.radius;
        j.src.cache_dir = opt.cache_dir;
        j.src.threads = opt.threads;
        j.n = n;
        j.seed = s;
        j.label = "generated";
        jobs.push_back(j);
      }
  }

  const auto header = sweep_csv_header();
  std::vector<SweepKey> have;
  int ok = 1;
  std::string err;
  if (root) {
    try {
      have = existing_rows(opt.csv, header);
    } catch (const std::exception& e) {
      ok = 0;
      err = e.what();
    }
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, comm);
  if (!ok) throw InputError(root ? err : "sweep: cannot resume from the CSV");
  long n_have = long(have.size());
  MPI_Bcast(&n_have, 1, MPI_LONG, 0, comm);
  if (!root) have.resize(size_t(n_have));
  if (n_have > 0) MPI_Bcast(have.data(), int(n_have * sizeof(SweepKey)), MPI_BYTE, 0, comm);

  std::FILE* out = nullptr;
  if (root) {
    const auto dir = std::filesystem::path(opt.csv).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
    const bool fresh = !std::filesystem::exists(opt.csv) || std::filesystem::file_size(opt.csv) == 0;
    out = std::fopen(opt.csv.c_str(), "a");
    if (!out) throw InputError("sweep: cannot write '" + opt.csv + "'");
    if (fresh) std::fprintf(out, "%s\n", join(header).c_str());
    std::fflush(out);
  }

  SweepSummary sum;
  sum.total = long(jobs.size() * opt.ratios.size() * opt.ksr.size());
  const double t0 = MPI_Wtime();
  double t_runs = 0;  // time spent in computed runs, for the estimate
  // The state after `finished` of the runs; the time left if the rest cost
  // what the computed ones did (resumed rows cost nothing).
  auto status = [&](const std::string& what) {
    if (!root || !opt.progress) return;
    const long finished = sum.done + sum.resumed + sum.skipped;
    const double left = sum.done > 0 ? t_runs / double(sum.done) * double(sum.total - finished) : -1;
    opt.progress({what, double(finished) / double(sum.total), left});
  };
  auto key_of = [&](const PackingJob& j, std::int64_t n, double ratio, double a) {
    return SweepKey{n, j.seed, ratio, a, opt.kn};
  };
  for (const auto& job : jobs) {
    // For generated packings, N is known before the packing exists: skip the
    // (slow) generation when all of its rows are in the CSV already.
    if (job.src.file.empty()) {
      bool all = true;
      for (double ratio : opt.ratios)
        for (double a : opt.ksr) all = all && contains(have, key_of(job, job.n, ratio, a));
      if (all) {
        sum.resumed += long(opt.ratios.size() * opt.ksr.size());
        continue;
      }
    }
    const double tp = MPI_Wtime();
    bool generated = false;
    if (job.src.file.empty())
      status("sweep: packing N=" + std::to_string(job.n) + " seed=" + std::to_string(job.seed));
    StudyPacking p;
    try {
      p = obtain_packing(job.src, comm, &generated);
    } catch (const std::exception& e) {
      // A packing that cannot be made (or read) costs its rows, not the whole sweep.
      say("sweep: skipped the packing " + (job.src.file.empty() ? "N=" + std::to_string(job.n) + " seed=" +
                                                                     std::to_string(job.seed)
                                                               : job.src.file) +
          ": " + e.what());
      sum.skipped += long(opt.ratios.size() * opt.ksr.size());
      continue;
    }
    const double t_packing = MPI_Wtime() - tp;
    t_runs += t_packing;
    const std::int64_t n = p.n;
    for (double ratio : opt.ratios) {
      std::vector<double> todo;
      for (double a : opt.ksr)
        if (contains(have, key_of(job, n, ratio, a)))
          ++sum.resumed;
        else
          todo.push_back(a);
      if (todo.empty()) continue;
      char what[160];
      std::snprintf(what, sizeof what, "N=%lld seed=%llu I_R=%g", (long long)n, (unsigned long long)job.seed,
                    ratio);
      if (auto why = too_small_for_ratio(p, ratio)) {
        say(std::string("sweep: skipped ") + what + ": " + *why);
        sum.skipped += long(todo.size());
        continue;
      }
      const double tm = MPI_Wtime();
      Model model;
      try {
        model = build_model(elastic_model_input(p.packing, ratio, opt.kn, opt.kn * todo.front(), job.label), comm);
      } catch (const InputError& e) {
        say(std::string("sweep: skipped ") + what + ": " + e.what());
        sum.skipped += long(todo.size());
        continue;
      }
      const double t_model = MPI_Wtime() - tm;
      t_runs += t_model;
      // Declared after the model, which it refers to, so it goes first.
      std::optional<HomogenizationOperators> ops;
      for (size_t k = 0; k < todo.size(); ++k) {
        const double a = todo[k];
        const double tr = MPI_Wtime();
        set_elastic_links(model, opt.kn, opt.kn * a);
        if (!ops || !opt.reuse) ops.emplace(model, opt.reuse);
        HomogenizationResult res;
        try {
          res = homogenize(model, *ops);
        } catch (const PetscFailure&) {
          throw;
        } catch (const std::runtime_error& e) {
          // A solve that does not converge (or a non-finite result) costs its row,
          // not the sweep. No row is written, so a re-run (e.g. with other solver
          // options) tries it again. Thrown on every rank alike (collective checks).
          char run[64];
          std::snprintf(run, sizeof run, " k_S/k_N=%g: ", a);
          say(std::string("sweep: skipped ") + what + run + e.what());
          ++sum.skipped;
          ops.reset();  // a set-up that failed half-way is nothing to build on
          continue;
        }
        // The packing and the model are made once and shared by the rows that use them.
        res.timings["packing"] = (k == 0 && generated) ? t_packing : 0.0;
        res.timings["model_setup"] = k == 0 ? t_model : 0.0;
        if (root) {
          std::fprintf(out, "%s\n", join(sweep_csv_row(key_of(job, n, ratio, a), job.label, model, res)).c_str());
          std::fflush(out);
        }
        t_runs += MPI_Wtime() - tr;
        ++sum.done;
        char line[512];
        std::snprintf(line, sizeof line, "sweep: %ld/%ld runs done (%s k_S/k_N=%g: E/k_N=%.5g nu=%.4f)",
                      sum.done + sum.resumed + sum.skipped, sum.total, what, a, res.constants.E_avg / opt.kn,
                      res.constants.nu_avg);
        status(line);
      }
    }
  }
  if (out) std::fclose(out);
  sum.wall_s = MPI_Wtime() - t0;
  return sum;
}

std::string default_cache_dir(const std::string& csv) {
  return (std::filesystem::path(csv).parent_path() / "packings").string();
}

void apply_sweep_petsc_options(SweepOptions& opt) {
  opt.reuse = read_option(opts::sweep_reuse);
  PetscBool set = PETSC_FALSE;
  LF_PETSC(PetscOptionsHasName(nullptr, nullptr, opts::count_modes.name, &set));
  if (!set) LF_PETSC(PetscOptionsSetValue(nullptr, opts::count_modes.name, opt.count_modes ? "true" : "false"));
}

std::string sweep_summary_line(const SweepSummary& s, const std::string& csv) {
  char b[1024];
  std::snprintf(b, sizeof b, "sweep: %ld runs: %ld computed, %ld already in %s, %ld skipped (impossible or failed); %.1f s",
                s.total, s.done, s.resumed, csv.c_str(), s.skipped, s.wall_s);
  return b;
}

}  // namespace linkfem
