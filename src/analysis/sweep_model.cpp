#include "analysis/sweep_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "materials/link_elastic.hpp"
#include "packing/generator.hpp"
#include "packing/packing_io.hpp"
#include "util/collective_error.hpp"
#include "util/error.hpp"

namespace linkfem {

std::string cached_packing_path(const std::string& cache_dir, std::int64_t n, std::uint64_t seed, double radius) {
  char name[128];
  std::snprintf(name, sizeof name, "packing_N%lld_s%llu_R%g.txt", static_cast<long long>(n),
                static_cast<unsigned long long>(seed), radius);
  return (std::filesystem::path(cache_dir) / name).string();
}

namespace {

/// obtain_packing's work, on one rank.
Packing read_or_generate(const PackingSource& src, bool* generated) {
  if (!src.file.empty()) return read_packing(src.file);
  GeneratorOptions opt;
  opt.n = src.n;
  opt.seed = src.seed;
  opt.radius = src.radius;
  opt.threads = src.threads;
  if (src.cache_dir.empty()) {
    *generated = true;
    return generate_packing(opt);
  }
  const std::string path = cached_packing_path(src.cache_dir, src.n, src.seed, src.radius);
  if (!std::filesystem::exists(path)) {
    std::filesystem::create_directories(src.cache_dir);
    write_packing(path, generate_packing(opt));
    *generated = true;
  }
  return read_packing(path);
}

}  // namespace

StudyPacking obtain_packing(const PackingSource& src, MPI_Comm comm, bool* generated) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  StudyPacking sp;
  bool made = false;
  agree_on_input_errors(comm, [&] {
    if (rank != 0) return;
    try {
      sp.packing = read_or_generate(src, &made);
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {  // a file system error, a generator that gave up
      throw InputError(e.what());
    }
  });
  double facts[6] = {double(sp.packing.size()), 0, sp.packing.cell.x(), sp.packing.cell.y(), sp.packing.cell.z(),
                     made ? 1.0 : 0.0};
  for (double r : sp.packing.r) facts[1] = std::max(facts[1], r);
  MPI_Bcast(facts, 6, MPI_DOUBLE, 0, comm);
  sp.n = std::int64_t(facts[0]);
  sp.r_max = facts[1];
  sp.cell = Eigen::Vector3d(facts[2], facts[3], facts[4]);
  if (generated) *generated = facts[5] != 0;
  return sp;
}

ModelInput elastic_model_input(const Packing& p, double ratio, double kn, double ks, const std::string& source,
                               const std::string& geometry) {
  ModelInput in;
  in.deck_path = source;
  in.analysis = "homogenization";
  in.packing = p;
  in.packing_source = source;
  LinksRule rule;
  rule.ratio = ratio;
  rule.material = 1;
  rule.geometry = geometry;
  in.links_rule = rule;
  MaterialInput mat;
  mat.id = 1;
  mat.type = "LinkElastic";
  mat.material = std::make_shared<LinkElastic>(kn, ks);
  in.materials[1] = mat;
  return in;
}

std::optional<std::string> too_small_for_ratio(const StudyPacking& p, double ratio) {
  const double reach = 2.0 * ratio * p.r_max, cmin = p.cell.minCoeff();
  if (reach < cmin) return std::nullopt;
  // N at this packing fraction whose cubic cell would exceed the reach (cell ∝ N^(1/3)).
  const double n_needed = double(p.n) * std::pow(reach / cmin, 3.0);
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
