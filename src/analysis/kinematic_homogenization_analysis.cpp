// `Analysis homogenization_kinematic [layer L]`: D_e of the cell under periodic
// and under kinematic (affine boundary layer) conditions, side by side, on the
// same particles and links. Prints both and writes
// OUTDIR/homogenization_kinematic.json.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "analysis/homogenization.hpp"
#include "analysis/kinematic_homogenization.hpp"
#include "model/model_input.hpp"
#include "output/json.hpp"
#include "registry/analysis_registry.hpp"

namespace linkfem {

namespace {

void write_constants(JsonWriter& j, const std::string& key, const Mat6& D, const ElasticConstants& c) {
  j.begin_object(key);
  j.value("D", Eigen::MatrixXd(D));
  j.vector("E", c.E);
  j.vector("G", c.G);
  j.value("E_avg", c.E_avg).value("nu_avg", c.nu_avg).value("G_t", c.G_t);
  j.end_object();
}

std::string line(const char* name, const ElasticConstants& c) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "  %-22s E_avg %12.5e  nu_avg %9.5f  G %12.5e %12.5e %12.5e\n", name, c.E_avg,
                c.nu_avg, c.G[0], c.G[1], c.G[2]);
  return buf;
}

class KinematicRunner : public AnalysisRunner {
 public:
  explicit KinematicRunner(double layer_in_radii) : layer_(layer_in_radii) {}

  int run(RunContext& ctx) override {
    const Model& m = ctx.model;
    double rmax = 0;
    for (double r : m.local_radius) rmax = std::max(rmax, r);
    MPI_Allreduce(MPI_IN_PLACE, &rmax, 1, MPI_DOUBLE, MPI_MAX, m.comm);
    const HomogenizationResult per = homogenize(m);
    const KinematicHomogenizationResult kin = homogenize_kinematic(m, layer_ * rmax);
    if (!ctx.root) return 0;
    const std::string path = (std::filesystem::path(ctx.output_dir) / "homogenization_kinematic.json").string();
    JsonWriter j;
    j.begin_object();
    j.value("linkfem_version", LINKFEM_VERSION);
    j.value("layer_over_R", layer_).value("layer", kin.layer);
    j.value("n_particles", long(m.stats.n_particles)).value("n_input_particles", long(m.stats.n_input_particles));
    j.value("n_boundary", long(kin.n_boundary)).value("n_interior", long(kin.n_interior));
    j.value("n_links", long(m.stats.n_links)).value("n_periodic_links", long(m.stats.n_periodic_links));
    j.value("packing_fraction", m.stats.packing_fraction);
    write_constants(j, "periodic", per.D, per.constants);
    write_constants(j, "kinematic", kin.D, kin.constants);
    write_constants(j, "kinematic_open", kin.D_open, kin.constants_open);
    write_constants(j, "affine", kin.D_affine, elastic_constants(kin.D_affine));
    j.value("open_reactions_D", Eigen::MatrixXd(kin.D_open_reactions));
    j.value("solver", kin.solver);
    j.begin_array("iterations");
    for (int k = 0; k < 6; ++k) j.value("", long(kin.iterations[k]));
    j.end_array();
    j.end_object();
    write_file_atomic(path, j.str());
    std::ostringstream o;
    o << "LinkFEM " << LINKFEM_VERSION << " - periodic vs kinematic boundary conditions\n";
    char buf[256];
    std::snprintf(buf, sizeof buf, "  particles %ld (%ld in the boundary layer of %.3g R), links %ld (%ld periodic)\n",
                  long(m.stats.n_particles), long(kin.n_boundary), layer_, long(m.stats.n_links),
                  long(m.stats.n_periodic_links));
    o << buf << line("periodic", per.constants) << line("kinematic", kin.constants)
      << line("kinematic, cut (open)", kin.constants_open) << line("affine bound (21)", elastic_constants(kin.D_affine));
    o << "results: " << path << "\n";
    std::fputs(o.str().c_str(), stdout);
    std::fflush(stdout);
    return 0;
  }

 private:
  double layer_;
};

ParamSpec params() {
  ParamSpec s;
  s.real("layer", "boundary layer: particles with centre within layer*R_max of a face move affinely")
      .min(0.0)
      .value(2.0);
  return s;
}

std::unique_ptr<AnalysisRunner> prepare(const ModelInput& in) {
  const ParamValues& p = in.analysis_params;
  const double layer = p.real("layer");
  // The links through the faces must join prescribed particles (see
  // kinematic_homogenization.hpp): the layer must reach the longest link.
  if (in.links_rule && layer < 2.0 * in.links_rule->ratio) {
    std::ostringstream msg;
    msg << "layer " << layer << " is thinner than the longest link 2*I_R = " << 2.0 * in.links_rule->ratio
        << " (in units of R): expected layer >= " << 2.0 * in.links_rule->ratio;
    throw p.error("layer", msg.str());
  }
  return std::make_unique<KinematicRunner>(layer);
}

}  // namespace

LINKFEM_REGISTER_ANALYSIS(homogenization_kinematic,
                          {"homogenization_kinematic", params, {}, prepare,
                           "D_e under periodic and kinematic (affine boundary layer) conditions, side by side"});

}  // namespace linkfem
