#include "analysis/sweep_model.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "materials/link_elastic.hpp"
#include "packing/generator.hpp"
#include "packing/packing_io.hpp"
#include "util/error.hpp"

namespace linkfem {

std::string cached_packing_path(const std::string& cache_dir, std::int64_t n, std::uint64_t seed, double radius) {
  char name[128];
  std::snprintf(name, sizeof name, "packing_N%lld_s%llu_R%g.txt", static_cast<long long>(n),
                static_cast<unsigned long long>(seed), radius);
  return (std::filesystem::path(cache_dir) / name).string();
}

Packing obtain_packing(const PackingSource& src, MPI_Comm comm, bool* generated) {
  if (generated) *generated = false;
  if (!src.file.empty()) return read_packing(src.file);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  GeneratorOptions opt;
  opt.n = src.n;
  opt.seed = src.seed;
  opt.radius = src.radius;
  opt.threads = src.threads;
  if (src.cache_dir.empty()) {
    // Every rank generates the same packing (deterministic per seed): no file needed.
    if (generated) *generated = true;
    return generate_packing(opt);
  }
  const std::string path = cached_packing_path(src.cache_dir, src.n, src.seed, src.radius);
  int made = 0;
  if (rank == 0 && !std::filesystem::exists(path)) {
    std::filesystem::create_directories(src.cache_dir);
    write_packing(path, generate_packing(opt));
    made = 1;
  }
  MPI_Bcast(&made, 1, MPI_INT, 0, comm);
  if (generated) *generated = made != 0;
  return read_packing(path);
}

ModelInput elastic_model_input(const Packing& p, double ratio, double kn, double ks, const std::string& source) {
  ModelInput in;
  in.deck_path = source;
  in.analysis = "homogenization";
  in.packing = p;
  in.packing_source = source;
  LinksRule rule;
  rule.ratio = ratio;
  rule.material = 1;
  in.links_rule = rule;
  MaterialInput mat;
  mat.id = 1;
  mat.type = "LinkElastic";
  mat.material = std::make_shared<LinkElastic>(kn, ks);
  in.materials[1] = mat;
  return in;
}

std::optional<std::string> too_small_for_ratio(const Packing& p, double ratio) {
  double rmax = 0;
  for (double r : p.r) rmax = std::max(rmax, r);
  const double reach = 2.0 * ratio * rmax, cmin = p.cell.minCoeff();
  if (reach < cmin) return std::nullopt;
  // N at this packing fraction whose cubic cell would exceed the reach (cell ∝ N^(1/3)).
  const double n_needed = double(p.size()) * std::pow(reach / cmin, 3.0);
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "the cell (side %.4g) is not larger than the link reach 2*I_R*R = %.4g at I_R = %g; "
                "use N > %.0f particles for this I_R",
                cmin, reach, ratio, std::ceil(n_needed));
  return std::string(buf);
}

void set_elastic_links(Model& m, double kn, double ks) {
  std::shared_ptr<const LinkMaterial> mat = std::make_shared<LinkElastic>(kn, ks);
  for (auto& [id, slot] : m.materials) {
    slot.type = "LinkElastic";
    slot.material = mat;
  }
  for (auto& l : m.links) l.material = mat.get();
}

}  // namespace linkfem
