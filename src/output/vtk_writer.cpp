#include "output/vtk_writer.hpp"

#include <mpi.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <algorithm>

#include "elements/particle_link.hpp"
#include "util/record_exchange.hpp"

namespace linkfem {

namespace {

std::FILE* open_or_throw(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  return f;
}

void data_array(std::FILE* f, const char* name, int comps, const std::vector<double>& v, size_t stride,
                size_t offset, size_t n) {
  std::fprintf(f, "<DataArray type=\"Float64\" Name=\"%s\" NumberOfComponents=\"%d\" format=\"ascii\">\n", name,
               comps);
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < comps; ++c) std::fprintf(f, "%.9g ", v[i * stride + offset + c]);
    std::fputc('\n', f);
  }
  std::fputs("</DataArray>\n", f);
}

void write_pvd(const std::string& path, const std::vector<std::pair<long, std::string>>& files) {
  std::FILE* f = open_or_throw(path);
  std::fputs("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n", f);
  for (const auto& [step, file] : files)
    std::fprintf(f, "<DataSet timestep=\"%ld\" part=\"0\" file=\"%s\"/>\n", step, file.c_str());
  std::fputs("</Collection>\n</VTKFile>\n", f);
  std::fclose(f);
}

}  // namespace

VtkSeries::VtkSeries(const Model& model, const std::string& output_dir, bool root)
    : model_(model), dir_(output_dir), root_(root) {
  if (root_) std::filesystem::create_directories(std::filesystem::path(dir_) / "vtk");
  // The particles' positions and radii, gathered once: ranks in order, each
  // with its own nodes in order, is node order.
  struct Point {
    double x[3], r;
  };
  std::vector<std::vector<Point>> to_root(1);
  for (Index n = model.owned_begin(); n < model.owned_particle_end(); ++n)
    to_root[0].push_back({{model.x(n).x(), model.x(n).y(), model.x(n).z()}, model.radius(n)});
  for (const Point& p : exchange_records(to_root, model.comm)) {
    positions_.insert(positions_.end(), p.x, p.x + 3);
    radii_.push_back(p.r);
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
  // This rank's particle rows of u and its links, packed, then gathered to
  // rank 0 (ranks in order: node order, and the links in rank order).
  const size_t nh = history_names_.size();
  // Per link: x_i(3) branch(3) damage inelastic(3) broken sigma(3) e_N(3) periodic history(nh)
  const size_t fields = 18 + nh;
  std::vector<std::vector<double>> to_root(1);
  std::vector<double>& mine = to_root[0];
  mine.reserve(s.model.links.size() * fields);
  for (size_t l = 0; l < s.model.links.size(); ++l) {
    const ModelLink& link = s.model.links[l];
    const auto& pl = link.element->link();
    const Vec3 xi = s.model.x(link.element->nodes()[0]), br = 2.0 * pl.half_branch();
    const Vec3 eN = pl.frame().row(0).transpose(), in = s.inelastic_strain(l), sig = s.links[l].stress;
    const double v[17] = {xi.x(),  xi.y(),  xi.z(),  br.x(),           br.y(), br.z(), s.damage(l), in.x(), in.y(),
                          in.z(),  double(s.broken(l)), sig.x(), sig.y(), sig.z(), eN.x(), eN.y(), eN.z()};
    mine.insert(mine.end(), v, v + 17);
    mine.push_back(link.element->num_nodes() == 3 ? 1.0 : 0.0);
    std::vector<double> h(nh, 0.0);
    const double* hc = s.history.committed(l);
    for (const auto& [id, cols] : history_columns_)
      if (id == link.material_id)
        for (size_t k = 0; k < cols.size(); ++k) h[size_t(cols[k])] = hc[k];
    mine.insert(mine.end(), h.begin(), h.end());
  }
  const std::vector<double> all = exchange_records(to_root, model_.comm);
  std::vector<std::vector<double>> u_root(1);
  const size_t owned = size_t(model_.owned_particle_end() - model_.owned_begin());
  u_root[0].assign(s.u.begin(), s.u.begin() + long(6 * owned));
  const std::vector<double> disp = exchange_records(u_root, model_.comm);

  if (root_) {
    char name[64];
    std::snprintf(name, sizeof name, "vtk/particles_%06ld.vtu", step);
    const std::string pfile = name;
    std::snprintf(name, sizeof name, "vtk/links_%06ld.vtu", step);
    const std::string lfile = name;
    const size_t np = size_t(model_.n_particle_nodes);
    {
      std::FILE* f = open_or_throw((std::filesystem::path(dir_) / pfile).string());
      std::fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"
                      "<UnstructuredGrid>\n<Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n", np, np);
      std::fputs("<Points>\n", f);
      data_array(f, "position", 3, positions_, 3, 0, np);
      std::fputs("</Points>\n<PointData Vectors=\"displacement\">\n", f);
      data_array(f, "displacement", 3, disp, 6, 0, np);
      data_array(f, "rotation", 3, disp, 6, 3, np);
      data_array(f, "radius", 1, radii_, 1, 0, np);
      std::fputs("</PointData>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n", f);
      for (size_t n = 0; n < np; ++n) std::fprintf(f, "%zu\n", n);
      std::fputs("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n", f);
      for (size_t n = 0; n < np; ++n) std::fprintf(f, "%zu\n", n + 1);
      std::fputs("</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n", f);
      for (size_t n = 0; n < np; ++n) std::fputs("1\n", f);  // VTK_VERTEX
      std::fputs("</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n", f);
      std::fclose(f);
    }
    {
      const size_t nl = all.size() / fields;
      std::vector<double> lp(6 * nl);
      for (size_t l = 0; l < nl; ++l) {
        const double* v = &all[l * fields];
        for (int c = 0; c < 3; ++c) lp[6 * l + c] = v[c], lp[6 * l + 3 + c] = v[c] + v[3 + c];
      }
      std::FILE* f = open_or_throw((std::filesystem::path(dir_) / lfile).string());
      std::fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"
                      "<UnstructuredGrid>\n<Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n", 2 * nl, nl);
      std::fputs("<Points>\n", f);
      data_array(f, "position", 3, lp, 3, 0, 2 * nl);
      std::fputs("</Points>\n<CellData Scalars=\"damage\">\n", f);
      data_array(f, "damage", 1, all, fields, 6, nl);
      data_array(f, "inelastic_strain", 3, all, fields, 7, nl);
      data_array(f, "broken", 1, all, fields, 10, nl);
      data_array(f, "sigma", 3, all, fields, 11, nl);
      data_array(f, "normal", 3, all, fields, 14, nl);
      data_array(f, "periodic", 1, all, fields, 17, nl);
      for (size_t k = 0; k < nh; ++k) data_array(f, history_names_[k].c_str(), 1, all, fields, 18 + k, nl);
      std::fputs("</CellData>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n", f);
      for (size_t l = 0; l < nl; ++l) std::fprintf(f, "%zu %zu\n", 2 * l, 2 * l + 1);
      std::fputs("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n", f);
      for (size_t l = 0; l < nl; ++l) std::fprintf(f, "%zu\n", 2 * l + 2);
      std::fputs("</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n", f);
      for (size_t l = 0; l < nl; ++l) std::fputs("3\n", f);  // VTK_LINE
      std::fputs("</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n", f);
      std::fclose(f);
    }
    particles_.emplace_back(step, pfile);
    links_.emplace_back(step, lfile);
  }
  finish();
}

void VtkSeries::finish() {
  if (!root_) return;
  write_pvd((std::filesystem::path(dir_) / "particles.pvd").string(), particles_);
  write_pvd((std::filesystem::path(dir_) / "links.pvd").string(), links_);
}

}  // namespace linkfem
