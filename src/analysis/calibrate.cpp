#include "analysis/calibrate.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "analysis/homogenization.hpp"
#include "analysis/sweep_model.hpp"
#include "model/build_model.hpp"
#include "util/error.hpp"

namespace linkfem {

namespace {

struct Sample {
  double E_over_kn = 0, nu = 0, E_std = 0, nu_std = 0;  // mean and sample std over the models
};

Sample evaluate(std::vector<Model>& models, double ksr) {
  std::vector<double> e, v;
  for (auto& m : models) {
    set_elastic_links(m, 1.0, ksr);
    const HomogenizationResult r = homogenize(m);
    e.push_back(r.constants.E_avg);
    v.push_back(r.constants.nu_avg);
  }
  auto stats = [](const std::vector<double>& x, double& mean, double& sd) {
    mean = 0;
    for (double a : x) mean += a;
    mean /= double(x.size());
    double s2 = 0;
    for (double a : x) s2 += (a - mean) * (a - mean);
    sd = x.size() > 1 ? std::sqrt(s2 / double(x.size() - 1)) : 0.0;
  };
  Sample s;
  stats(e, s.E_over_kn, s.E_std);
  stats(v, s.nu, s.nu_std);
  return s;
}

/// The model of packing `k` (0-based: seed first_seed + k, or packing_files[k];
/// k == seeds: the check packing).
Model model_for(const CalibrateOptions& o, int k, double ratio, MPI_Comm comm) {
  const std::uint64_t seed = o.first_seed + std::uint64_t(k);
  PackingSource src;
  if (!o.packing_files.empty()) src.file = k < o.seeds ? o.packing_files[size_t(k)] : o.check_packing;
  src.n = o.n;
  src.seed = seed;
  src.radius = o.radius;
  src.cache_dir = o.cache_dir;
  src.threads = o.threads;
  const StudyPacking p = obtain_packing(src, comm);
  const bool power = o.geometry == "power";
  if (auto why = too_small_for_ratio(p, ratio); why && !power) throw InputError("calibrate: " + *why);
  return build_model(elastic_model_input(p.packing, ratio, 1.0, 1.0, "generated", o.geometry), comm);
}

/// (26) solved for k_S/k_N: the starting guess of the root find.
double analytic_ksr(double nu) { return (1.0 - 4.0 * nu) / (1.0 + nu); }

template <class... Args>
std::string fmt(const char* f, Args... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, args...);
  return buf;
}

}  // namespace

CalibrationResult calibrate(const CalibrateOptions& o, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  auto say = [&](const std::string& s) {
    if (rank == 0 && o.progress) o.progress(s);
  };
  if (!(o.E > 0)) throw InputError("calibrate: --E must be > 0, got " + fmt("%g", o.E));
  if (!(o.nu > -1.0 && o.nu < 0.5))
    throw InputError(fmt("calibrate: nu = %g is outside (-1, 0.5), the range of any isotropic elastic solid; "
                         "the particle model reaches nu -> -1 only as k_S/k_N -> infinity and at most about 0.34 "
                         "(I_R near 1, k_S -> 0)",
                         o.nu));
  if (o.geometry != "sphere" && o.geometry != "power")
    throw InputError("calibrate: --geometry expects 'sphere' or 'power', got '" + o.geometry + "'");
  const bool power = o.geometry == "power";
  if (!power && !(o.ratio >= 1.0)) throw InputError("calibrate: --ratio must be >= 1");
  if (o.seeds < 1) throw InputError("calibrate: --seeds must be >= 1");
  if (!o.packing_files.empty() && (int(o.packing_files.size()) != o.seeds || o.check_packing.empty()))
    throw InputError("calibrate: with packing files, give one per seed and a check packing");
  if (!(o.ksr_min > 0 && o.ksr_max > o.ksr_min)) throw InputError("calibrate: bad k_S/k_N search range");

  CalibrationResult res;
  res.nu_min = res.nu_max = std::numeric_limits<double>::quiet_NaN();
  std::vector<Model> models;
  for (int k = 0; k < o.seeds; ++k) {
    say(fmt("calibrate: packing and model %d of %d", k + 1, o.seeds));
    models.push_back(model_for(o, k, o.ratio, comm));
  }
  res.n = models.front().stats.n_input_particles;

  // f(x) = ν̄(e^x) − ν_target decreases with x = ln(k_S/k_N).
  const double x_lo = std::log(o.ksr_min), x_hi = std::log(o.ksr_max);
  auto f = [&](double x, Sample* s) {
    const Sample v = evaluate(models, std::exp(x));
    ++res.evaluations;
    say(fmt("calibrate: evaluation %d: k_S/k_N = %.6g: nu = %.6f, E/k_N = %.6g", res.evaluations, std::exp(x), v.nu,
            v.E_over_kn));
    if (s) *s = v;
    return v.nu - o.nu;
  };
  double a = std::log(std::clamp(analytic_ksr(o.nu), o.ksr_min, o.ksr_max));
  Sample sa;
  double fa = f(a, &sa);
  // Bracket: walk towards the root by factors of 4 in k_S/k_N, stopping at the range's ends.
  double b = a, fb = fa;
  Sample sb = sa;
  const double step = std::log(4.0);
  while (fa * fb > 0) {
    const double dir = fa > 0 ? 1.0 : -1.0;  // ν too high → more shear stiffness
    const double edge = dir > 0 ? x_hi : x_lo;
    if (b == edge) break;
    a = b, fa = fb, sa = sb;
    b = dir > 0 ? std::min(b + step, x_hi) : std::max(b - step, x_lo);
    fb = f(b, &sb);
  }
  if (b == x_lo) res.nu_max = sb.nu;
  if (b == x_hi) res.nu_min = sb.nu;
  if (fa * fb > 0) {
    res.reachable = false;
    if (fb < 0 && power) {
      res.message = fmt("nu = %g is above what geometry power reaches: nu <= %.4f (at k_S/k_N = %g, the smallest "
                        "searched); geometry sphere with an interaction ratio near 1 reaches about 0.34",
                        o.nu, sb.nu, o.ksr_min);
    } else if (fb < 0) {  // even the smallest k_S/k_N gives a lower ν than the target
      res.message = fmt("nu = %g is above what the model reaches at I_R = %g: nu <= %.4f (at k_S/k_N = %g, ", o.nu,
                        o.ratio, sb.nu, o.ksr_min) +
                    std::string("the smallest searched). Smaller interaction ratios reach higher nu "
                                "(about 0.34 at I_R = 1.05, 1/4 for large I_R by (26)):");
      // Look for an I_R that reaches it: ν_max(I_R) grows as I_R falls (docs/model.md §4).
      for (double r : {2.0, 1.6, 1.4, 1.3, 1.2, 1.1, 1.05}) {
        if (r >= o.ratio) continue;
        Model m = model_for(o, 0, r, comm);
        set_elastic_links(m, 1.0, o.ksr_min);
        const double numax = homogenize(m).constants.nu_avg;
        say(fmt("calibrate: I_R = %g reaches nu = %.4f at k_S/k_N = %g", r, numax, o.ksr_min));
        if (numax > o.nu + 0.005) {  // a margin for the scatter between packings
          res.suggested_ratio = r;
          break;
        }
      }
      res.message += res.suggested_ratio ? fmt(" try --ratio %g.", *res.suggested_ratio)
                                         : std::string(" no I_R >= 1.05 reaches it.");
    } else {
      res.message = (power ? fmt("nu = %g is below what geometry power reaches with k_S/k_N <= %g: nu >= %.4f. ", o.nu,
                                 o.ksr_max, sb.nu)
                           : fmt("nu = %g is below what the model reaches at I_R = %g with k_S/k_N <= %g: nu >= %.4f. ",
                                 o.nu, o.ratio, o.ksr_max, sb.nu)) +
                    fmt("nu tends to -1 only as k_S/k_N -> infinity, for every I_R (26); this target needs "
                        "k_S/k_N beyond %g.",
                        o.ksr_max);
    }
    return res;
  }
  // Illinois (modified regula falsi) in x on [a, b].
  double x = b, fx = fb;
  Sample sx = sb;
  if (std::abs(fa) < std::abs(fb)) x = a, fx = fa, sx = sa;
  int side = 0;
  while (std::abs(fx) > o.nu_tol && std::abs(b - a) > 1e-9 && res.evaluations < 60) {
    x = (a * fb - b * fa) / (fb - fa);
    fx = f(x, &sx);
    if (fx * fb < 0) {
      a = b, fa = fb;
      side = 0;
    } else {
      if (side == 1) fa *= 0.5;
      side = 1;
    }
    b = x, fb = fx;
  }
  res.reachable = true;
  res.ksr = std::exp(x);
  res.E_over_kn = sx.E_over_kn;
  res.kn = o.E / sx.E_over_kn;
  res.ks = res.ksr * res.kn;
  res.E = o.E;  // by construction of k_N from the seed mean
  res.nu = sx.nu;
  res.E_std = sx.E_std * res.kn;
  res.nu_std = sx.nu_std;

  // Check on a packing the calibration has not seen.
  res.check.seed = o.packing_files.empty() ? o.first_seed + std::uint64_t(o.seeds) : 0;
  Model fresh = model_for(o, o.seeds, o.ratio, comm);
  set_elastic_links(fresh, res.kn, res.ks);
  const HomogenizationResult r = homogenize(fresh);
  res.check.E = r.constants.E_avg;
  res.check.nu = r.constants.nu_avg;
  res.check.E_error = (res.check.E - o.E) / o.E;
  res.check.nu_error = res.check.nu - o.nu;
  return res;
}

}  // namespace linkfem
