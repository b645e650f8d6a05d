#include "output/vtk_writer.hpp"

#include <mpi.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "elements/particle_link.hpp"
#include "util/record_exchange.hpp"

namespace linkfem {

namespace {

constexpr int kLinkFields = 17;  // x_i(3) branch(3) omega kappa esp1 esp2 sigma(3) e_N(3) periodic

int slot_of(const LinkMaterial& m, const std::string& name) {
  const auto names = m.history_names();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return int(i);
  return -1;
}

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
}

void VtkSeries::write(QuasiStaticSolver& solver, const StepResult& r) {
  // Displacements of all nodes on rank 0.
  Vec u = solver.displacement();
  VecScatter sc;
  Vec u0;
  if (VecScatterCreateToZero(u, &sc, &u0)) throw std::runtime_error("VTK: scatter to rank 0 failed");
  VecScatterBegin(sc, u, u0, INSERT_VALUES, SCATTER_FORWARD);
  VecScatterEnd(sc, u, u0, INSERT_VALUES, SCATTER_FORWARD);

  // This rank's links, packed, then gathered to rank 0.
  std::vector<double> mine;
  mine.reserve(model_.links.size() * kLinkFields);
  HistoryStore& h = solver.history();
  solver.assembler().for_each_link(u, [&](const LinkState& ls) {
    const auto& pl = ls.link->element->link();
    const Index i = ls.link->element->nodes()[0];
    const Vec3 xi = model_.x(i), br = 2.0 * pl.half_branch();
    const double* hc = h.committed(ls.index);
    auto get = [&](const char* n) {
      const int k = slot_of(*ls.link->material, n);
      return k >= 0 ? hc[k] : 0.0;
    };
    const Vec3 eN = pl.frame().row(0).transpose();
    const double v[kLinkFields] = {xi.x(), xi.y(), xi.z(), br.x(), br.y(), br.z(), get("omega"), get("kappa"),
                                   get("eps_sp1"), get("eps_sp2"), ls.stress[0], ls.stress[1], ls.stress[2],
                                   eN.x(), eN.y(), eN.z(), ls.link->element->num_nodes() == 3 ? 1.0 : 0.0};
    mine.insert(mine.end(), v, v + kLinkFields);
  });
  int n_mine = int(mine.size()), size = 1;
  MPI_Comm_size(model_.comm, &size);
  std::vector<int> counts(size), displs(size);
  MPI_Gather(&n_mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, model_.comm);
  std::vector<double> all;
  if (root_) {
    int tot = 0;
    for (int k = 0; k < size; ++k) displs[k] = tot, tot += counts[k];
    all.resize(tot);
  }
  MPI_Gatherv(mine.data(), n_mine, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0,
              model_.comm);

  if (root_) {
    char name[64];
    std::snprintf(name, sizeof name, "vtk/particles_%06ld.vtu", r.step);
    const std::string pfile = name;
    std::snprintf(name, sizeof name, "vtk/links_%06ld.vtu", r.step);
    const std::string lfile = name;
    const size_t np = size_t(model_.n_particle_nodes);
    std::vector<double> disp(6 * np);
    const PetscScalar* a;
    VecGetArrayRead(u0, &a);
    for (size_t n = 0; n < np; ++n) {
      for (int c = 0; c < 6; ++c) disp[6 * n + c] = a[6 * n + c];
    }
    VecRestoreArrayRead(u0, &a);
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
      const size_t nl = all.size() / kLinkFields;
      std::vector<double> lp(6 * nl), esp(3 * nl, 0.0);
      for (size_t l = 0; l < nl; ++l) {
        const double* v = &all[l * kLinkFields];
        for (int c = 0; c < 3; ++c) lp[6 * l + c] = v[c], lp[6 * l + 3 + c] = v[c] + v[3 + c];
        esp[3 * l] = v[8], esp[3 * l + 1] = v[9];
      }
      std::FILE* f = open_or_throw((std::filesystem::path(dir_) / lfile).string());
      std::fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"
                      "<UnstructuredGrid>\n<Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n", 2 * nl, nl);
      std::fputs("<Points>\n", f);
      data_array(f, "position", 3, lp, 3, 0, 2 * nl);
      std::fputs("</Points>\n<CellData Scalars=\"omega\">\n", f);
      data_array(f, "omega", 1, all, kLinkFields, 6, nl);
      data_array(f, "kappa", 1, all, kLinkFields, 7, nl);
      data_array(f, "eps_sp", 3, esp, 3, 0, nl);
      data_array(f, "sigma", 3, all, kLinkFields, 10, nl);
      data_array(f, "normal", 3, all, kLinkFields, 13, nl);
      data_array(f, "periodic", 1, all, kLinkFields, 16, nl);
      std::fputs("</CellData>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n", f);
      for (size_t l = 0; l < nl; ++l) std::fprintf(f, "%zu %zu\n", 2 * l, 2 * l + 1);
      std::fputs("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n", f);
      for (size_t l = 0; l < nl; ++l) std::fprintf(f, "%zu\n", 2 * l + 2);
      std::fputs("</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n", f);
      for (size_t l = 0; l < nl; ++l) std::fputs("3\n", f);  // VTK_LINE
      std::fputs("</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n", f);
      std::fclose(f);
    }
    particles_.emplace_back(r.step, pfile);
    links_.emplace_back(r.step, lfile);
  }
  VecScatterDestroy(&sc);
  VecDestroy(&u0);
  finish();
}

void VtkSeries::finish() {
  if (!root_) return;
  write_pvd((std::filesystem::path(dir_) / "particles.pvd").string(), particles_);
  write_pvd((std::filesystem::path(dir_) / "links.pvd").string(), links_);
}

}  // namespace linkfem
