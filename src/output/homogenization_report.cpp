#include "output/homogenization_report.hpp"

#include <cstdio>
#include <sstream>

#include "output/json.hpp"

namespace linkfem {

void write_homogenization_json(const std::string& path, const Model& m, const HomogenizationResult& r) {
  const auto& c = r.constants;
  const auto& s = m.stats;
  JsonWriter j;
  j.begin_object();
  j.value("linkfem_version", LINKFEM_VERSION);
  j.value("D", Eigen::MatrixXd(r.D));
  j.value("C", Eigen::MatrixXd(c.C));
  j.vector("E", c.E);
  j.value("nu", Eigen::MatrixXd(c.nu));
  j.vector("G", c.G);
  j.value("E_avg", c.E_avg);
  j.value("nu_avg", c.nu_avg);
  j.value("G_t", c.G_t);
  j.begin_object("anisotropy");
  j.value("dE", c.anisotropy.dE).value("dnu", c.anisotropy.dnu).value("dG", c.anisotropy.dG);
  j.value("delta", c.anisotropy.delta);
  j.end_object();
  j.begin_object("analytic").value("E", r.analytic.E).value("nu", r.analytic.nu).end_object();
  j.value("affine_D", Eigen::MatrixXd(r.D_affine));
  j.value("love_weber_D", Eigen::MatrixXd(r.D_love_weber));
  j.value("n_particles", long(s.n_particles));
  j.value("n_input_particles", long(s.n_input_particles));
  j.value("n_links", long(s.n_links));
  j.value("n_periodic_links", long(s.n_periodic_links));
  j.value("n_rattlers", long(s.n_rattlers));
  j.value("n_links_removed", long(s.n_links_removed));
  j.value("n_two_link_particles", long(s.n_two_link));
  j.value("zero_energy_modes", r.zero_energy_modes);
  j.begin_array("mechanism_particles");
  for (Index p : r.mechanism_particles) j.value("", long(p));
  j.end_array();
  j.value("packing_fraction", s.packing_fraction);
  j.value("volume", m.volume);
  j.value("sum_link_length_over_volume", s.sum_link_length / m.volume);
  j.value("sum_area_length_over_volume", r.sum_area_length / m.volume);
  j.value("solver", r.solver);
  j.value("matrix_nonzeros", r.matrix_nonzeros);
  j.value("matrix_mallocs", r.matrix_mallocs);
  j.begin_array("iterations");
  for (int k = 0; k < 6; ++k) j.value("", long(r.iterations[k]));
  j.end_array();
  j.begin_object("timings");
  for (const auto& [phase, t] : r.timings) j.value(phase, t);
  j.end_object();
  j.begin_object("memory");
  for (const auto& [what, mb] : r.memory) j.value(what, mb);
  j.end_object();
  if (!r.hardware.empty()) {
    j.begin_object("hardware");
    for (const auto& [what, v] : r.hardware) j.value(what, v);
    j.end_object();
  }
  j.end_object();
  write_file_atomic(path, j.str());
}

std::string homogenization_summary(const Model& m, const ModelInput& in, const HomogenizationResult& r) {
  const auto& c = r.constants;
  const auto& s = m.stats;
  std::ostringstream o;
  char buf[2048];
  o << "LinkFEM " << LINKFEM_VERSION << " - elastic homogenization\n";
  o << "  deck            " << in.deck_path << "\n  packing         " << in.packing_source << "\n";
  std::snprintf(buf, sizeof buf, "  cell            %.6g x %.6g x %.6g   (V = %.6g, packing fraction %.4f)\n",
                m.cell.x(), m.cell.y(), m.cell.z(), m.volume, s.packing_fraction);
  o << buf;
  std::snprintf(buf, sizeof buf,
                "  particles       %ld kept of %ld (%ld rattlers removed, %ld with 2 links)\n"
                "  links           %ld (%ld periodic; %ld removed with rattlers)\n",
                long(s.n_particles), long(s.n_input_particles), long(s.n_rattlers), long(s.n_two_link),
                long(s.n_links), long(s.n_periodic_links), long(s.n_links_removed));
  o << buf;
  if (r.zero_energy_modes >= 0)
    o << "  zero-energy modes " << r.zero_energy_modes << " (handled by the stabilised preconditioner)\n";
  if (!r.mechanism_particles.empty()) {
    o << "  particles in them (input index" << (r.mechanism_particles.size() >= 100 ? ", first 100" : "") << "):";
    for (size_t k = 0; k < r.mechanism_particles.size() && k < 20; ++k) o << " " << r.mechanism_particles[k];
    if (r.mechanism_particles.size() > 20) o << " ... (all in homogenization.json)";
    o << "\n";
  }
  o << "  solver          " << r.solver << ", iterations";
  for (int k = 0; k < 6; ++k) o << " " << r.iterations[k];
  o << "\n\n  D_e (Voigt xx yy zz yz zx xy, engineering shear)\n";
  for (int i = 0; i < 6; ++i) {
    o << "   ";
    for (int jj = 0; jj < 6; ++jj) {
      std::snprintf(buf, sizeof buf, " %12.5e", r.D(i, jj));
      o << buf;
    }
    o << "\n";
  }
  const double lw = r.love_weber_disagreement;
  std::snprintf(buf, sizeof buf,
                "  Love-Weber average agrees to %.2e (relative)\n\n"
                "  E   %12.5e %12.5e %12.5e   avg %.6g\n"
                "  nu  %8.5f %8.5f %8.5f %8.5f %8.5f %8.5f   avg %.6f\n"
                "  G   %12.5e %12.5e %12.5e   (G_t = %.6g)\n"
                "  anisotropy  dE/E %.4f  dnu/nu %.4f  dG/G %.4f  delta/E %.4f\n"
                "  analytic (26)-(27)  E %.6g  nu %.6f   (numerical/analytic E %.4f)\n",
                lw, c.E[0], c.E[1], c.E[2], c.E_avg, c.nu(0, 1), c.nu(0, 2), c.nu(1, 0), c.nu(1, 2), c.nu(2, 0),
                c.nu(2, 1), c.nu_avg, c.G[0], c.G[1], c.G[2], c.G_t, c.anisotropy.dE, c.anisotropy.dnu,
                c.anisotropy.dG, c.anisotropy.delta, r.analytic.E, r.analytic.nu, c.E_avg / r.analytic.E);
  o << buf << "  timings [s]    ";
  for (const auto& [phase, t] : r.timings) {
    std::snprintf(buf, sizeof buf, " %s %.3f", phase.c_str(), t);
    o << buf;
  }
  o << "\n";
  if (r.memory.count("peak_rss_max_rank")) {
    std::snprintf(buf, sizeof buf, "  peak memory    %.1f MiB on the largest rank, %.1f MiB on %g rank(s)\n",
                  r.memory.at("peak_rss_max_rank"), r.memory.at("peak_rss_sum"), r.memory.at("ranks"));
    o << buf;
  }
  if (r.memory.count("setup_peak_rss_max_rank")) {
    std::snprintf(buf, sizeof buf, "  after set-up   %.1f MiB on the largest rank, %.1f MiB on all\n",
                  r.memory.at("setup_peak_rss_max_rank"), r.memory.at("setup_peak_rss_sum"));
    o << buf;
  }
  if (!r.hardware.empty()) {
    const auto& h = r.hardware;
    std::snprintf(buf, sizeof buf,
                  "  hardware bound triad %.1f GB/s (measured now); SpMV of P %.3g ms = %.2f of the bound; "
                  "assembly %.2f of it; six solves = %.0f SpMV (%.1f per CG iteration), solver set-up = %.0f SpMV\n",
                  h.at("triad_GBps"), 1e3 * h.at("spmv_s"), h.at("spmv_fraction_of_bound"),
                  h.at("assembly_fraction_of_bound"), h.at("solve_in_spmv"), h.at("spmv_per_iteration"),
                  h.at("solver_setup_in_spmv"));
    o << buf;
  }
  return o.str();
}

}  // namespace linkfem
