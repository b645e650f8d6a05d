#include "packing/fire.hpp"

#include <algorithm>
#include <cmath>

#include "packing/parallel.hpp"

namespace linkfem {

FireResult fire_minimize(SoftSpheres& s, const FireOptions& opt) {
  const std::size_t n = s.size();
  const std::size_t nb = block_count(n);
  std::fill(s.v.begin(), s.v.end(), Eigen::Vector3d::Zero());
  double dt = opt.dt0, alpha = opt.alpha0;
  int n_pos = 0;
  FireResult res;
  std::vector<double> block_max(nb);
  double mean_force = 0;  // mean contact force at the last step with pair sums
  for (std::int64_t it = 0;; ++it) {
    // The pair sums cost a third of an evaluation and change slowly, so
    // they are taken every check_every steps (and at the bound): the tests
    // that need them (unjammed, too soft) are made then, and the force test
    // uses the mean contact force of the last such step.
    const bool check = it % opt.check_every == 0 || it >= opt.max_iterations;
    const ForceSums fs = compute_forces(s, check);
    res.iterations = it + 1;
    if (check) {
      res.sums = fs;
      mean_force = fs.contacts > 0 ? fs.overlap_sum / fs.contacts : 0.0;
      if (opt.on_report && it > 0 && it % opt.report_every == 0) opt.on_report(it, fs);
      if (fs.energy < opt.unjammed_energy * static_cast<double>(n)) {
        res.unjammed = true;
        return res;
      }
      if (it >= opt.max_iterations) return res;
      if (fs.contacts > 0 && fs.overlap_sum < opt.min_mean_overlap * fs.contacts) {
        res.too_soft = true;
        return res;
      }
    } else {
      res.sums.f2 = fs.f2, res.sums.fv = fs.fv, res.sums.v2 = fs.v2;
    }
    if (std::sqrt(fs.f2 / n) < opt.force_tol * mean_force) {
      res.converged = true;
      return res;
    }
    // FIRE: downhill → mix v towards f and speed up; uphill → step back half a
    // step, stop, slow down.
    double mix_v = 1.0, mix_f = 0.0, back = 0.0;
    if (fs.fv > 0) {
      mix_v = 1.0 - alpha;
      mix_f = fs.f2 > 0 ? alpha * std::sqrt(fs.v2 / fs.f2) : 0.0;
      if (++n_pos > opt.n_delay) {
        dt = std::min(dt * opt.f_inc, opt.dt_max);
        alpha *= opt.f_alpha;
      }
    } else {
      back = 0.5 * dt;
      mix_v = 0.0;
      n_pos = 0;
      dt *= opt.f_dec;
      alpha = opt.alpha0;
    }
    parallel_blocks(nb, s.threads, [&](std::size_t b) {
      const std::size_t lo = b * kPackingBlock, hi = std::min(n, lo + kPackingBlock);
      double mx = 0;
      for (std::size_t i = lo; i < hi; ++i) {
        if (back > 0) s.x[i] -= back * s.v[i];
        Eigen::Vector3d vi = mix_v * s.v[i] + mix_f * s.f[i];
        vi += dt * s.f[i];  // semi-implicit Euler, unit mass
        s.v[i] = vi;
        s.x[i] += dt * vi;
        mx = std::max(mx, (s.x[i] - s.x_at_build[i]).squaredNorm());
      }
      block_max[b] = mx;
    });
    // A pair listed apart by more than r_i + r_j + skin (or the one cutoff
    // 2 r_max + skin) cannot overlap until some particle has moved skin/2.
    const double max_disp = std::sqrt(*std::max_element(block_max.begin(), block_max.end()));
    if (2 * max_disp > s.skin) s.rebuild();
  }
}

}  // namespace linkfem
