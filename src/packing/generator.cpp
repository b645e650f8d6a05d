// The jamming protocol (O'Hern et al. 2003, Phys. Rev. E 68 011306, run from
// above): random centres at φ_start, FIRE to the nearest energy minimum, then
// affine decompression steps towards the jamming point φ_J, each followed by
// FIRE, with φ_J extrapolated from the linear fall of the mean overlap. A step
// that unjams the packing (energy vanishes) is undone and the interval is
// bisected. The accepted state is the last jammed one: a real end point, with
// forces balanced, energy > 0 and overlaps below the target.
#include "packing/generator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numeric>
#include <sstream>
#include <thread>

#include "packing/fire.hpp"
#include "packing/neighbor_list.hpp"
#include "packing/rng.hpp"
#include "packing/soft_spheres.hpp"
#include "util/error.hpp"
#include "util/warnings.hpp"

namespace linkfem {
namespace {

/// Below this many particles one thread is faster than starting threads.
constexpr std::int64_t kThreadedFrom = 20000;

void check_options(const GeneratorOptions& o) {
  auto bad = [](const std::string& m) { throw InputError(m); };
  if (o.n < 16) bad("pack: n must be at least 16 (a smaller cell is not wider than 2 diameters)");
  if (o.n > 2'000'000'000) bad("pack: n must be below 2e9");
  if (!(o.radius > 0) || !std::isfinite(o.radius)) bad("pack: radius must be positive and finite");
  if (!(o.polydispersity >= 0 && o.polydispersity <= 0.3))
    bad("pack: polydispersity must be in [0, 0.3]");
  if (!(o.phi_start > 0.6 && o.phi_start < 0.9)) bad("pack: phi_start must be in (0.6, 0.9)");
  if (!(o.overlap_target > 0 && o.overlap_target < 0.1))
    bad("pack: overlap_target must be in (0, 0.1)");
  if (!(o.max_overlap >= 0 && o.max_overlap < 0.1)) bad("pack: max_overlap must be in [0, 0.1)");
  if (!(o.force_tol > 0 && o.force_tol < 0.1)) bad("pack: force_tol must be in (0, 0.1)");
  if (o.threads < 0) bad("pack: threads must be >= 0");
  if (o.max_final_iterations < 1) bad("pack: max_final_iterations must be >= 1");
  if (!o.radii.equal()) {
    if (o.polydispersity != 0) bad("pack: polydispersity and a size distribution ('radii') exclude each other");
    check_size_distribution(o.radii, "pack: radii");
  }
}

/// A kept state. The radii are kept with the centres because the particles
/// are renumbered along the way (SoftSpheres::rebuild keeps them in Morton order).
struct Saved {
  Eigen::Vector3d box;
  std::vector<Eigen::Vector3d> x;
  std::vector<double> r;
};

}  // namespace

Packing generate_packing(const GeneratorOptions& opt, GeneratorReport* report) {
  check_options(opt);
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const std::size_t n = static_cast<std::size_t>(opt.n);
  int threads = opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, threads);
  if (opt.n < kThreadedFrom) threads = 1;

  // Random start: radii first, then centres, all from one stream.
  PackingRng rng(opt.seed);
  SoftSpheres s;
  s.threads = threads;
  s.r.resize(n);
  // Internal lengths are in mean diameters. A size distribution's radii are
  // divided by a power of two near the mean diameter, so that the written
  // radii are exactly the sampled ones.
  double unit = 2 * opt.radius;
  if (opt.radii.equal()) {
    for (auto& ri : s.r) ri = 0.5 * (1 + opt.polydispersity * (2 * rng.uniform() - 1));
  } else {
    double sum = 0;
    for (auto& ri : s.r) sum += ri = opt.radii.sample_radius(rng);
    unit = std::exp2(std::round(std::log2(2 * sum / n)));
    for (auto& ri : s.r) ri /= unit;
  }
  double vs = 0;
  for (double ri : s.r) vs += 4.0 / 3.0 * M_PI * ri * ri * ri;
  const double side = std::cbrt(vs / opt.phi_start);
  s.box = Eigen::Vector3d::Constant(side);
  s.x.resize(n);
  for (auto& xi : s.x)
    for (int k = 0; k < 3; ++k) xi[k] = rng.uniform() * side;
  s.v.assign(n, Eigen::Vector3d::Zero());
  s.f.assign(n, Eigen::Vector3d::Zero());
  const double rmax = *std::max_element(s.r.begin(), s.r.end());
  // The box only grows after the start, so the skin that fits now fits later.
  s.skin = std::min(0.25, 0.49 * side - 2 * rmax);
  if (s.skin < 0.02)
    throw InputError("pack: n = " + std::to_string(opt.n) +
                     " is too small for a periodic cell wider than 2 diameters");
  s.rebuild();

  FireOptions fo;
  fo.force_tol = opt.force_tol;
  int stage_no = 0;
  double last_print = 0;
  fo.on_report = [&](std::int64_t it, const ForceSums& fs) {
    if (!opt.progress) return;
    const double t = elapsed();
    if (t - last_print < opt.progress_interval) return;
    last_print = t;
    char line[256];
    const double fbar = fs.contacts ? fs.overlap_sum / fs.contacts : 0;
    std::snprintf(line, sizeof line,
                  "pack: stage %d step %lld phi %.6f E/N %.3e F/f %.2e overlap/R %.2e",
                  stage_no, static_cast<long long>(it), s.packing_fraction(), fs.energy / n,
                  fbar > 0 ? std::sqrt(fs.f2 / n) / fbar : 0.0, 2 * fbar);
    opt.progress(line);
  };

  GeneratorReport rep;
  // One stage: affine scaling to phi_target, then FIRE to force tolerance `tol`.
  auto run_stage = [&](double phi_target, double tol, double min_overlap = 0) {
    const double phi = s.packing_fraction();
    if (phi_target != phi) s.scale(std::cbrt(phi / phi_target));
    ++stage_no;
    fo.force_tol = tol;
    const bool strict = tol <= opt.force_tol;
    // Stages on the way only need a rough minimum; the final one is bounded
    // so that a marginal packing cannot run for ever (its residual is reported).
    fo.max_iterations = strict ? opt.max_final_iterations : 5000;
    fo.min_mean_overlap = 0.5 * min_overlap;  // per R → per diameter
    const FireResult fr = fire_minimize(s, fo);
    GeneratorStage st;
    st.phi = s.packing_fraction();
    st.energy_per_particle = fr.sums.energy / n;
    st.mean_overlap = fr.sums.contacts ? 2 * fr.sums.overlap_sum / fr.sums.contacts : 0;
    st.pressure = fr.sums.virial / (3 * s.box.prod());
    st.iterations = fr.iterations;
    st.jammed = !fr.unjammed;
    st.converged = fr.converged;
    st.too_soft = fr.too_soft;
    st.strict = strict;
    st.force_residual = fr.sums.contacts && fr.sums.overlap_sum > 0
                            ? std::sqrt(fr.sums.f2 / n) / (fr.sums.overlap_sum / fr.sums.contacts)
                            : 0.0;
    rep.stages.push_back(st);
    rep.iterations += fr.iterations;
    if (opt.progress) {
      char line[256];
      std::snprintf(line, sizeof line,
                    "pack: stage %d %s phi %.7f E/N %.3e overlap/R %.3e iterations %lld",
                    stage_no,
                    fr.converged  ? "jammed  "
                    : fr.unjammed ? "unjammed"
                    : fr.too_soft ? "too soft"
                                  : "no conv.",
                    st.phi, st.energy_per_particle, st.mean_overlap,
                    static_cast<long long>(fr.iterations));
      opt.progress(line);
    }
    return st;
  };

  // 1. Quench the random start; if it is not jammed (a start below φ_J is
  //    allowed), compress until it is. Stages on the way to jamming only need
  //    a rough minimum (their mean overlap guides the next step), so they use
  //    a loose force tolerance; the state finally accepted is relaxed to the
  //    strict one, where a soft, slowly relaxing packing may still unjam.
  const double loose = std::max(opt.force_tol, 1e-2);
  GeneratorStage cur = run_stage(opt.phi_start, loose);
  while (!cur.jammed) {
    if (cur.phi > 0.95) throw InputError("pack: no jammed state found below phi = 0.95");
    cur = run_stage(cur.phi + 0.02, loose);
  }
  // 2. Decompress towards φ_J. `saved` holds the last jammed states (newest
  //    last), `lo` the highest φ known to unjam.
  struct Kept {
    Saved state;
    GeneratorStage stage;
  };
  std::vector<Kept> saved{{Saved{s.box, s.x, s.r}, cur}};
  bool extrapolate = false;  // the last two kept states are consecutive on one path
  double lo = 0;
  auto restore_last = [&] {
    s.box = saved.back().state.box;
    s.x = saved.back().state.x;
    s.r = saved.back().state.r;
    s.rebuild();
    extrapolate = false;
  };
  for (;;) {
    const GeneratorStage& hi = saved.back().stage;
    if (hi.mean_overlap <= opt.overlap_target || (hi.phi - lo) < 1e-9 * hi.phi) {
      if (hi.strict && hi.converged) break;
      // Relax the candidate fully at the same φ. Should it relax to far
      // smaller overlaps (it was nearly unjammed: a slow, marginal state),
      // compress it a little and relax again; mean overlap/R ≈ 0.6 (φ − φ_J)
      // for these packings, so Δφ ≈ 0.8 target brings it to about half the target.
      cur = run_stage(hi.phi, opt.force_tol, 0.2 * opt.overlap_target);
      for (int k = 0; k < 3 && cur.too_soft; ++k)
        cur = run_stage(cur.phi + 0.8 * opt.overlap_target, opt.force_tol,
                        k < 2 ? 0.2 * opt.overlap_target : 0.0);
      if (cur.jammed) {
        saved.back() = Kept{Saved{s.box, s.x, s.r}, cur};
        if (cur.mean_overlap <= opt.overlap_target || !cur.converged) break;
        continue;  // relaxed to a larger overlap: decompress on
      }
      lo = hi.phi;
      saved.pop_back();
      if (saved.empty()) throw InputError("pack: lost the jammed state (raise --max-iterations, or try another seed)");
      restore_last();
      continue;
    }
    double phi_j;
    const GeneratorStage* prev = saved.size() > 1 ? &saved[saved.size() - 2].stage : nullptr;
    if (extrapolate && prev && prev->mean_overlap > hi.mean_overlap) {
      // The mean overlap falls linearly to 0 at φ_J (harmonic contacts).
      phi_j = hi.phi - hi.mean_overlap * (prev->phi - hi.phi) / (prev->mean_overlap - hi.mean_overlap);
    } else {
      // Affine guess: expanding by the mean overlap separates the mean contact.
      phi_j = hi.phi / std::pow(1 + 0.5 * hi.mean_overlap, 3);
    }
    // Aim at a tenth of the present excess (a quarter after the cruder affine
    // guess), never below the overlap target, and inside the bracket (lo, hi).
    const double keep = std::max(extrapolate ? 0.1 : 0.25, 0.7 * opt.overlap_target / hi.mean_overlap);
    double target = phi_j + std::min(keep, 0.9) * (hi.phi - phi_j);
    if (!(target > lo && target < hi.phi)) target = 0.5 * (lo + hi.phi);
    cur = run_stage(target, loose);
    if (cur.jammed) {
      saved.push_back(Kept{Saved{s.box, s.x, s.r}, cur});
      if (saved.size() > 3) saved.erase(saved.begin());  // memory stays O(N)
      extrapolate = true;
    } else {
      lo = target;
      restore_last();
    }
  }
  s.box = saved.back().state.box;
  s.x = saved.back().state.x;
  s.r = saved.back().state.r;
  const GeneratorStage hi_stage = saved.back().stage;

  // 3. To the user's length unit (mean diameter 1 → 2R), cell [0, C).
  Packing p;
  p.cell = s.box * unit;
  p.x.resize(n);
  p.r.resize(n);
  auto wrap = [&](Eigen::Vector3d& xi) {
    for (int k = 0; k < 3; ++k) {
      xi[k] -= p.cell[k] * std::floor(xi[k] / p.cell[k]);
      if (xi[k] >= p.cell[k] || xi[k] < 0) xi[k] = 0;
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = s.x[i] * unit;
    wrap(p.x[i]);
    p.r[i] = s.r[i] * unit;
  }
  rep.phi_jammed = p.packing_fraction();
  ContactNetwork jammed_network;
  rep.jammed = contact_stats(p, 0.0, threads, &jammed_network);
  rep.energy_per_particle = hi_stage.energy_per_particle;
  rep.force_residual = hi_stage.force_residual;
  rep.converged = hi_stage.converged;
  if (!rep.converged) {
    // The packing is written (it is jammed and usable), but not relaxed to
    // the force balance asked for: say so rather than leave it to the table.
    char w[400];
    std::snprintf(w, sizeof w,
                  "pack: the final relaxation stopped at its iteration limit (%lld FIRE iterations) with a force "
                  "residual %.2e of the mean contact force, %.3g times the tolerance %.1e: the packing is jammed "
                  "but not in force balance to the tolerance (raise --max-iterations, or try another seed)",
                  static_cast<long long>(hi_stage.iterations), hi_stage.force_residual,
                  hi_stage.force_residual / opt.force_tol, opt.force_tol);
    warn(w);
  }
  rep.pressure = hi_stage.pressure;

  // 4. Clean-up: if any overlap exceeds max_overlap·R, expand positions and
  //    cell until none does (the contacts stay within the touch tolerance).
  if (rep.jammed.max_overlap > opt.max_overlap) {
    // overlap/R = 2(1 − d/σ) → d/σ must reach 1 − max_overlap/2; the tiny
    // extra factor absorbs rounding.
    const double scale =
        (1 - 0.5 * opt.max_overlap) / rep.jammed.min_distance_ratio * (1 + 4e-16);
    p.cell *= scale;
    for (auto& xi : p.x) xi *= scale, wrap(xi);
    rep.cleanup_scale = scale;
  }
  rep.touching = contact_stats(p, rep.touch_tol, threads);
  rep.n = opt.n;
  rep.seed = opt.seed;
  rep.radius = opt.radii.equal() ? opt.radius : std::accumulate(p.r.begin(), p.r.end(), 0.0) / n;
  rep.radii = opt.radii.describe();
  rep.r_min = *std::min_element(p.r.begin(), p.r.end());
  rep.r_max = *std::max_element(p.r.begin(), p.r.end());
  rep.classes = size_class_stats(p, size_class_edges(opt.radii, p.r), jammed_network);
  rep.phi = p.packing_fraction();
  rep.cell = p.cell[0];
  rep.list_builds = s.builds;
  rep.threads = threads;
  rep.wall_s = elapsed();
  rep.cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  if (report) *report = std::move(rep);
  return p;
}

namespace {
void json_contacts(std::ostringstream& o, const char* name, const ContactStats& c, bool last) {
  o << "  \"" << name << "\": {\"contacts\": " << c.contacts << ", \"z_all\": " << c.z_all
    << ", \"z_nonrattler\": " << c.z_nonrattler << ", \"rattlers\": " << c.rattlers
    << ", \"rattler_fraction\": " << (c.particles ? double(c.rattlers) / c.particles : 0.0)
    << ", \"mean_overlap_R\": " << c.mean_overlap << ", \"max_overlap_R\": " << c.max_overlap
    << ", \"min_distance_ratio\": " << c.min_distance_ratio << ", \"gaps\": [";
  for (size_t k = 0; k < c.gaps.size(); ++k) {
    auto num = [](double v) {
      std::ostringstream s;
      s.precision(3);
      if (std::isinf(v))
        s << (v < 0 ? "\"-inf\"" : "\"inf\"");
      else
        s << v;
      return s.str();
    };
    o << (k ? ", " : "") << "[" << num(c.gaps[k].lo) << ", " << num(c.gaps[k].hi) << ", "
      << c.gaps[k].count << "]";
  }
  o << "]}" << (last ? "\n" : ",\n");
}
}  // namespace

std::string report_to_json(const GeneratorReport& r) {
  std::ostringstream o;
  o.precision(10);
  o << "{\n  \"n\": " << r.n << ",\n  \"seed\": " << r.seed << ",\n  \"radius\": " << r.radius
    << ",\n  \"cell\": " << r.cell << ",\n  \"phi\": " << r.phi
    << ",\n  \"phi_jammed\": " << r.phi_jammed << ",\n  \"z_nonrattler\": " << r.jammed.z_nonrattler
    << ",\n  \"rattler_fraction\": "
    << (r.jammed.particles ? double(r.jammed.rattlers) / r.jammed.particles : 0.0)
    << ",\n  \"mean_overlap_R\": " << r.touching.mean_overlap
    << ",\n  \"max_overlap_R\": " << r.touching.max_overlap
    << ",\n  \"energy_per_particle\": " << r.energy_per_particle
    << ",\n  \"force_residual\": " << r.force_residual
    << ",\n  \"converged\": " << (r.converged ? "true" : "false")
    << ",\n  \"pressure\": " << r.pressure << ",\n  \"cleanup_scale\": " << r.cleanup_scale
    << ",\n  \"touch_tol\": " << r.touch_tol << ",\n  \"iterations\": " << r.iterations
    << ",\n  \"list_builds\": " << r.list_builds << ",\n  \"threads\": " << r.threads
    << ",\n  \"wall_s\": " << r.wall_s << ",\n  \"cpu_s\": " << r.cpu_s << ",\n  \"stages\": [";
  for (size_t k = 0; k < r.stages.size(); ++k) {
    const auto& s = r.stages[k];
    o << (k ? ", " : "") << "{\"phi\": " << s.phi << ", \"energy_per_particle\": "
      << s.energy_per_particle << ", \"mean_overlap_R\": " << s.mean_overlap
      << ", \"force_residual\": " << s.force_residual << ", \"iterations\": " << s.iterations << ", \"jammed\": " << (s.jammed ? "true" : "false")
      << ", \"converged\": " << (s.converged ? "true" : "false") << ", \"strict\": " << (s.strict ? "true" : "false")
      << "}";
  }
  o << "],\n  \"radii\": \"" << r.radii << "\",\n  \"r_min\": " << r.r_min << ",\n  \"r_max\": " << r.r_max
    << ",\n  \"size_classes\": [";
  for (size_t k = 0; k < r.classes.size(); ++k) {
    const auto& c = r.classes[k];
    o << (k ? ", " : "") << "{\"r_lo\": " << c.r_lo << ", \"r_hi\": " << c.r_hi << ", \"count\": " << c.count
      << ", \"phi\": " << c.phi << ", \"z\": " << c.z << ", \"rattlers\": " << c.rattlers
      << ", \"z_nonrattler\": " << c.z_nonrattler << "}";
  }
  o << "],\n";
  json_contacts(o, "jammed_contacts", r.jammed, false);
  json_contacts(o, "touching_contacts", r.touching, true);
  o << "}\n";
  return o.str();
}

std::string report_summary(const GeneratorReport& r) {
  char buf[1024];
  const auto& j = r.jammed;
  const auto& t = r.touching;
  std::snprintf(
      buf, sizeof buf,
      "packing: N = %lld, seed %llu, R = %g, cell C = %.10g\n"
      "  phi = %.6f (jammed state %.6f, %zu stages, %lld FIRE iterations)\n"
      "  contacts at jamming: z = %.4f without rattlers (%.2f %% rattlers), %.4f with them\n"
      "  final force residual %.1e of the mean contact force (%s)\n"
      "  overlaps after clean-up: mean %.2e R, max %.2e R (clean-up scale %.3e)\n"
      "  pairs within 2R(1 + %.0e): %lld, z = %.4f without rattlers\n"
      "  wall time %.2f s on %d thread%s (CPU time %.2f s)\n",
      static_cast<long long>(r.n), static_cast<unsigned long long>(r.seed), r.radius, r.cell,
      r.phi, r.phi_jammed, r.stages.size(), static_cast<long long>(r.iterations), j.z_nonrattler,
      j.particles ? 100.0 * j.rattlers / j.particles : 0.0, j.z_all, r.force_residual,
      r.converged ? "converged" : "iteration limit", t.mean_overlap,
      t.max_overlap, r.cleanup_scale - 1, r.touch_tol, static_cast<long long>(t.contacts),
      t.z_nonrattler, r.wall_s, r.threads, r.threads == 1 ? "" : "s", r.cpu_s);
  std::string out = buf;
  if (r.classes.size() > 1) {
    std::snprintf(buf, sizeof buf, "  radii: %s, %.6g to %.6g (mean %.6g)\n", r.radii.c_str(), r.r_min, r.r_max,
                  r.radius);
    out += buf;
    out += "  size class (radius)        count      phi   z at jamming  rattlers  z without rattlers\n";
    for (const auto& c : r.classes) {
      std::snprintf(buf, sizeof buf, "  [%9.4g, %9.4g] %10lld %8.5f %14.4f %8.2f %% %19.4f\n", c.r_lo, c.r_hi,
                    static_cast<long long>(c.count), c.phi, c.z, c.count ? 100.0 * c.rattlers / c.count : 0.0,
                    c.z_nonrattler);
      out += buf;
    }
  }
  return out;
}

}  // namespace linkfem
