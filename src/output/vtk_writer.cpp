#include "output/vtk_writer.hpp"

#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <stdexcept>

#include "elements/particle_link.hpp"
#include "output/facets.hpp"
#include "util/record_exchange.hpp"

namespace linkfem {

namespace {

namespace fs = std::filesystem;

void write_pvd(const std::string& path, const std::vector<std::pair<long, std::string>>& files) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  std::fputs("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n", f);
  for (const auto& [step, file] : files)
    std::fprintf(f, "<DataSet timestep=\"%ld\" part=\"0\" file=\"%s\"/>\n", step, file.c_str());
  std::fputs("</Collection>\n</VTKFile>\n", f);
  std::fclose(f);
}

/// The files KIND_NNNNNN.vtu in dir/vtk with NNNNNN ≤ last, in step order:
/// the part of the series an interrupted run wrote before its restart.
std::vector<std::pair<long, std::string>> earlier_files(const std::string& dir, const std::string& kind, long last) {
  std::vector<std::pair<long, std::string>> out;
  const fs::path vtk = fs::path(dir) / "vtk";
  if (last <= 0 || !fs::is_directory(vtk)) return out;
  const std::regex name(kind + "_([0-9]{6,})\\.vtu");
  for (const auto& e : fs::directory_iterator(vtk)) {
    std::smatch m;
    const std::string f = e.path().filename().string();
    if (std::regex_match(f, m, name) && std::stol(m[1]) <= last) out.emplace_back(std::stol(m[1]), "vtk/" + f);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Per-facet numbers gathered to rank 0, in this order.
enum Slot : int {
  kVertices = 0,                       // kFacetVertices × 3
  kDamage = 3 * kFacetVertices,
  kBroken, kOpening, kSliding,
  kStress, kNormal = kStress + 3, kImage = kNormal + 3,
  kArea = kImage + 3, kLength, kGlobalId,
  kHistory  // then one slot per history name
};

}  // namespace

VtkSeries::VtkSeries(const Model& model, const std::string& output_dir, bool root, VtkEncoding encoding,
                     long resume_step)
    : model_(model), dir_(output_dir), root_(root), encoding_(encoding) {
  if (root_) {
    fs::create_directories(fs::path(dir_) / "vtk");
    particles_ = earlier_files(dir_, "particles", resume_step);
    facets_ = earlier_files(dir_, "facets", resume_step);
  }
  // The particles' positions, radii and input indices, gathered once: ranks
  // in order, each with its own nodes in order, is node order.
  struct Point {
    double x[3], r;
    std::int64_t index;
  };
  std::vector<std::vector<Point>> to_root(1);
  for (Index n = model.owned_begin(); n < model.owned_particle_end(); ++n)
    to_root[0].push_back({{model.x(n).x(), model.x(n).y(), model.x(n).z()}, model.radius(n), model.particle(n)});
  for (const Point& p : exchange_records(to_root, model.comm)) {
    positions_.insert(positions_.end(), p.x, p.x + 3);
    radii_.push_back(p.r);
    particle_index_.push_back(p.index);
  }
  for (const auto& [id, slot] : model.materials) {
    std::vector<int> cols;
    for (const auto& n : slot.material->history_names()) {
      const auto it = std::find(history_names_.begin(), history_names_.end(), n);
      cols.push_back(int(it - history_names_.begin()));
      if (it == history_names_.end()) history_names_.push_back(n);
    }
    history_columns_.emplace_back(id, cols);
  }
}

void VtkSeries::write(const SolutionView& s, long step) {
  // This rank's particle rows of u and its facets, packed, then gathered to
  // rank 0 (ranks in order: node order, and the links in rank order, as in
  // results.h5).
  const size_t per = kHistory + history_names_.size();
  std::vector<std::vector<double>> to_root(1);
  std::vector<double>& mine = to_root[0];
  mine.resize(s.model.links.size() * per, 0.0);
  for (size_t l = 0; l < s.model.links.size(); ++l) {
    const ModelLink& link = s.model.links[l];
    const ParticleLink& pl = link.element->link();
    double* v = &mine[l * per];
    const auto poly = facet_polygon(link, s.model);
    for (int k = 0; k < kFacetVertices; ++k)
      for (int c = 0; c < 3; ++c) v[kVertices + 3 * k + c] = poly[size_t(k)][c];
    v[kDamage] = s.damage(l);
    v[kBroken] = s.broken(l);
    v[kOpening] = s.opening(l);
    v[kSliding] = s.sliding(l);
    const Vec3 eN = pl.frame().row(0).transpose();
    const Eigen::Vector3i k = link_shift(link);
    for (int c = 0; c < 3; ++c) {
      v[kStress + c] = s.links[l].stress[c];
      v[kNormal + c] = eN[c];
      v[kImage + c] = k[c];
    }
    v[kArea] = pl.area();
    v[kLength] = pl.length();
    v[kGlobalId] = double(link.global_id);
    const double* hc = s.history.committed(l);
    for (const auto& [id, cols] : history_columns_)
      if (id == link.material_id)
        for (size_t c = 0; c < cols.size(); ++c) v[kHistory + size_t(cols[c])] = hc[c];
  }
  const std::vector<double> all = exchange_records(to_root, model_.comm);
  std::vector<std::vector<double>> u_root(1);
  const size_t owned = size_t(model_.owned_particle_end() - model_.owned_begin());
  u_root[0].assign(s.u.begin(), s.u.begin() + long(6 * owned));
  const std::vector<double> u = exchange_records(u_root, model_.comm);
  if (!root_) return;

  char name[64];
  std::snprintf(name, sizeof name, "vtk/particles_%06ld.vtu", step);
  const std::string pfile = name;
  std::snprintf(name, sizeof name, "vtk/facets_%06ld.vtu", step);
  const std::string ffile = name;
  {
    const size_t np = radii_.size();
    std::vector<double> disp(3 * np), rot(3 * np);
    for (size_t n = 0; n < np; ++n)
      for (int c = 0; c < 3; ++c) disp[3 * n + c] = u[6 * n + c], rot[3 * n + c] = u[6 * n + 3 + c];
    VtuFile f(encoding_);
    f.add<double>(VtuFile::Points, "position", 3, positions_);
    f.add<double>(VtuFile::PointData, "displacement", 3, disp);
    f.add<double>(VtuFile::PointData, "rotation", 3, rot);
    f.add<double>(VtuFile::PointData, "radius", 1, radii_);
    f.add<std::int64_t>(VtuFile::PointData, "particle_index", 1, particle_index_);
    f.cells(np, np, 1, 1);  // VTK_VERTEX
    f.write((fs::path(dir_) / pfile).string());
  }
  {
    const size_t nf = all.size() / per;
    auto column = [&](int slot, int comps) {
      std::vector<double> c(nf * size_t(comps));
      for (size_t l = 0; l < nf; ++l)
        for (int k = 0; k < comps; ++k) c[l * size_t(comps) + size_t(k)] = all[l * per + size_t(slot + k)];
      return c;
    };
    std::vector<float> pts(nf * 3 * kFacetVertices);
    for (size_t l = 0; l < nf; ++l)
      for (int k = 0; k < 3 * kFacetVertices; ++k) pts[l * 3 * kFacetVertices + size_t(k)] = float(all[l * per + size_t(k)]);
    std::vector<std::uint8_t> broken(nf), periodic(nf);
    std::vector<std::int32_t> image(3 * nf);
    std::vector<std::int64_t> id(nf);
    for (size_t l = 0; l < nf; ++l) {
      const double* v = &all[l * per];
      broken[l] = v[kBroken] != 0;
      for (int c = 0; c < 3; ++c) image[3 * l + size_t(c)] = std::int32_t(v[kImage + c]);
      periodic[l] = v[kImage] != 0 || v[kImage + 1] != 0 || v[kImage + 2] != 0;
      id[l] = std::int64_t(v[kGlobalId]);
    }
    const auto damage = column(kDamage, 1), opening = column(kOpening, 1), sliding = column(kSliding, 1);
    const auto stress = column(kStress, 3), normal = column(kNormal, 3);
    const auto area = column(kArea, 1), length = column(kLength, 1);
    std::vector<std::vector<double>> history;
    for (size_t k = 0; k < history_names_.size(); ++k) history.push_back(column(int(kHistory + k), 1));
    VtuFile f(encoding_);
    f.add<float>(VtuFile::Points, "position", 3, pts);
    f.add<double>(VtuFile::CellData, "damage", 1, damage);
    f.add<std::uint8_t>(VtuFile::CellData, "broken", 1, broken);
    f.add<double>(VtuFile::CellData, "opening", 1, opening);
    f.add<double>(VtuFile::CellData, "sliding", 1, sliding);
    f.add<double>(VtuFile::CellData, "stress", 3, stress);
    f.add<double>(VtuFile::CellData, "normal", 3, normal);
    f.add<std::uint8_t>(VtuFile::CellData, "periodic", 1, periodic);
    f.add<std::int32_t>(VtuFile::CellData, "image", 3, image);
    f.add<double>(VtuFile::CellData, "area", 1, area);
    f.add<double>(VtuFile::CellData, "length", 1, length);
    f.add<std::int64_t>(VtuFile::CellData, "link_id", 1, id);
    for (size_t k = 0; k < history_names_.size(); ++k)
      f.add<double>(VtuFile::CellData, history_names_[k], 1, history[k]);
    f.cells(nf * kFacetVertices, nf, kFacetVertices, 7);  // VTK_POLYGON
    f.write((fs::path(dir_) / ffile).string());
  }
  while (!particles_.empty() && particles_.back().first >= step) particles_.pop_back();
  while (!facets_.empty() && facets_.back().first >= step) facets_.pop_back();
  particles_.emplace_back(step, pfile);
  facets_.emplace_back(step, ffile);
  finish();
}

void VtkSeries::finish() {
  if (!root_) return;
  write_pvd((fs::path(dir_) / "particles.pvd").string(), particles_);
  write_pvd((fs::path(dir_) / "facets.pvd").string(), facets_);
}

}  // namespace linkfem
