#include "output/hdf5_results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "elements/particle_link.hpp"
#include "output/facets.hpp"
#include "output/hdf5_io.hpp"
#include "output/xdmf_writer.hpp"

namespace linkfem {

using namespace h5;

namespace {

/// The facet polygons (facets.hpp) of this rank's links: /links/facet_points
/// (m·kFacetVertices × 3, the vertices of link l in rows l·k … l·k + k − 1)
/// and /links/facet_polygons (m × k, those row numbers: the connectivity an
/// XDMF Polygon topology reads).
void write_facets(hid_t lg, const Model& m, hsize_t nl, hsize_t off) {
  constexpr hsize_t k = kFacetVertices;
  std::vector<double> pts;
  std::vector<std::int64_t> conn;
  pts.reserve(m.links.size() * k * 3);
  for (size_t l = 0; l < m.links.size(); ++l) {
    for (const Vec3& v : facet_polygon(m.links[l], m)) pts.insert(pts.end(), v.data(), v.data() + 3);
    for (hsize_t c = 0; c < k; ++c) conn.push_back(std::int64_t((off + l) * k + c));
  }
  write_rows(lg, "facet_points", nl * k, 3, off * k, m.links.size() * k, pts.data());
  write_rows(lg, "facet_polygons", nl, k, off, m.links.size(), conn.data());
}

void write_model(hid_t f, const Model& m, const std::string& deck_text, const std::string& deck_path) {
  write_attr(f, "linkfem_version", std::string(LINKFEM_VERSION));
  write_attr(f, "deck_text", deck_text);
  write_attr(f, "deck_path", deck_path);
  write_attr(f, "last_step", 0L);
  write_attr(f, "cell", m.cell.data(), 3);
  write_attr(f, "volume", m.volume);

  const hsize_t np = hsize_t(m.n_particle_nodes);
  const hsize_t b = hsize_t(std::min(m.owned_begin(), m.n_particle_nodes));
  const hsize_t e = hsize_t(std::min(m.owned_end(), m.n_particle_nodes));
  // The owned nodes come first in the model's local arrays.
  std::vector<std::int64_t> pi(m.local_particle.begin(), m.local_particle.begin() + long(e - b));
  std::vector<double> x, rad(m.local_radius.begin(), m.local_radius.begin() + long(e - b));
  for (hsize_t n = b; n < e; ++n) x.insert(x.end(), m.x(n).data(), m.x(n).data() + 3);
  const hid_t g = make_group(f, "nodes");
  write_rows(g, "particle_index", np, kOneD, b, e - b, pi.data());
  write_rows(g, "x", np, 3, b, e - b, x.data());
  write_rows(g, "radius", np, kOneD, b, e - b, rad.data());
  std::vector<std::int64_t> vertex(e - b);
  for (hsize_t n = b; n < e; ++n) vertex[n - b] = std::int64_t(n);
  write_rows(g, "vertex", np, kOneD, b, e - b, vertex.data());  // XDMF's Polyvertex connectivity
  H5Gclose(g);

  hsize_t nl = 0;
  const hsize_t off = link_offset(m, &nl), ml = m.links.size();
  std::vector<std::int64_t> gid, ends, nodes, shift, mat;
  std::vector<double> area, length, normal;
  for (const auto& l : m.links) {
    const Vec3 eN = l.element->link().frame().row(0).transpose();
    normal.insert(normal.end(), eN.data(), eN.data() + 3);
    const auto nd = l.element->nodes();
    gid.push_back(l.global_id);
    ends.insert(ends.end(), {m.particle(nd[0]), m.particle(nd[1])});
    nodes.insert(nodes.end(), {nd[0], nd[1]});
    const Eigen::Vector3i k = link_shift(l);
    shift.insert(shift.end(), {k[0], k[1], k[2]});
    mat.push_back(l.material_id);
    area.push_back(l.element->link().area());
    length.push_back(l.element->link().length());
  }
  const hid_t lg = make_group(f, "links");
  write_rows(lg, "global_id", nl, kOneD, off, ml, gid.data());
  write_rows(lg, "particles", nl, 2, off, ml, ends.data());
  write_rows(lg, "nodes", nl, 2, off, ml, nodes.data());
  write_rows(lg, "shift", nl, 3, off, ml, shift.data());
  write_rows(lg, "material_id", nl, kOneD, off, ml, mat.data());
  write_rows(lg, "area", nl, kOneD, off, ml, area.data());
  write_rows(lg, "length", nl, kOneD, off, ml, length.data());
  write_rows(lg, "normal", nl, 3, off, ml, normal.data());
  write_facets(lg, m, nl, off);
  for (const auto& [id, slot] : m.materials) {
    std::string names;
    for (const auto& n : slot.material->history_names()) names += (names.empty() ? "" : ",") + n;
    write_attr(lg, ("history_names_" + std::to_string(id)).c_str(), names);
    write_attr(lg, ("material_type_" + std::to_string(id)).c_str(), slot.type);
  }
  H5Gclose(lg);

  const hid_t sg = make_group(f, "steps");
  H5Gclose(sg);
  const hid_t mg = make_group(f, "macro");
  for (const auto& c : step_fields()) {
    const hsize_t cols = hsize_t(c.components);
    const hsize_t dims[2] = {0, cols}, maxd[2] = {H5S_UNLIMITED, cols}, chunk[2] = {64, cols};
    const hid_t space = H5Screate_simple(2, dims, maxd);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 2, chunk);
    const hid_t d =
        check(H5Dcreate2(mg, c.name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), c.name);
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(space);
  }
  H5Gclose(mg);
}

/// Collective: set /macro/NAME to `rows` rows; when `row` is given, rank 0
/// writes it as the last one.
void macro_row(hid_t f, const StepField& c, hsize_t rows, const double* row) {
  const std::string path = std::string("macro/") + c.name;
  const hid_t d = check(H5Dopen2(f, path.c_str(), H5P_DEFAULT), c.name);
  const hsize_t dims[2] = {rows, hsize_t(c.components)};
  H5Dset_extent(d, dims);
  if (row) {
    int rank = 0;
    MPI_Comm comm;
    MPI_Info info;
    const hid_t fapl = H5Fget_access_plist(f);
    H5Pget_fapl_mpio(fapl, &comm, &info);
    H5Pclose(fapl);
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_free(&comm);
    if (info != MPI_INFO_NULL) MPI_Info_free(&info);
    const hid_t space = H5Dget_space(d);
    const hsize_t start[2] = {rows - 1, 0}, count[2] = {1, hsize_t(c.components)};
    const hid_t mem = H5Screate_simple(2, count, nullptr);
    if (rank == 0) {
      H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
    } else {
      H5Sselect_none(space);
      H5Sselect_none(mem);
    }
    const hid_t dxpl = H5Pcreate(H5P_DATASET_XFER);
    H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, mem, space, dxpl, row);
    H5Pclose(dxpl);
    H5Sclose(mem);
    H5Sclose(space);
  }
  H5Dclose(d);
}

std::string step_name(long step) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "steps/%06ld", step);
  return buf;
}

/// What the XDMF description needs to know of the file.
XdmfLayout xdmf_layout(const Model& m, const std::string& path) {
  XdmfLayout l;
  l.h5_name = std::filesystem::path(path).filename().string();
  l.n_particles = long(m.n_particle_nodes);
  hsize_t nl = 0;
  link_offset(m, &nl);
  l.n_links = long(nl);
  l.facet_vertices = kFacetVertices;
  l.history_columns.assign(history_columns(m), "");
  for (const auto& [id, slot] : m.materials) {
    const auto names = slot.material->history_names();
    for (size_t c = 0; c < names.size(); ++c)
      l.history_columns[c] = l.history_columns[c].empty() || l.history_columns[c] == names[c]
                                 ? names[c]
                                 : "history_" + std::to_string(c);
  }
  return l;
}

}  // namespace

Hdf5Results::Hdf5Results(const Model& model, const std::string& path, const std::string& deck_text,
                         const std::string& deck_path, long resume_step)
    : model_(model), path_(path) {
  if (resume_step > 0) {
    // Go on in the file of the interrupted run when it holds this model.
    int exists = model.rank() == 0 && std::filesystem::exists(path);
    MPI_Bcast(&exists, 1, MPI_INT, 0, model.comm);
    if (exists) {
      file_ = open_file(path, model.comm, H5F_ACC_RDWR);
      bool same = false;
      if (file_ >= 0) {
        try {
          hsize_t np = 0, nl = 0, total = 0;
          dataset_shape(file_, "nodes/particle_index", &np);
          dataset_shape(file_, "links/global_id", &nl);
          link_offset(model, &total);
          same = np == hsize_t(model.n_particle_nodes) && nl == total &&
                 read_attr<std::int64_t>(file_, "last_step").at(0) >= resume_step &&
                 H5Lexists(file_, "links/facet_polygons", H5P_DEFAULT) > 0;
          for (const auto& c : step_fields())
            same = same && H5Lexists(file_, ("macro/" + std::string(c.name)).c_str(), H5P_DEFAULT) > 0;
        } catch (const std::runtime_error&) {
          same = false;
        }
      }
      if (same) {
        for (long s = resume_step + 1; H5Lexists(file_, step_name(s).c_str(), H5P_DEFAULT) > 0; ++s)
          H5Ldelete(file_, step_name(s).c_str(), H5P_DEFAULT);
        for (const auto& c : step_fields()) macro_row(file_, c, hsize_t(resume_step), nullptr);
        for (long s = 1; s <= resume_step; ++s)
          if (H5Lexists(file_, step_name(s).c_str(), H5P_DEFAULT) > 0) steps_.push_back(s);
        write_attr(file_, "last_step", resume_step);
        write_attr(file_, "restarted_deck_text", deck_text);
        H5Fflush(file_, H5F_SCOPE_GLOBAL);
        start_xdmf();
        return;
      }
      if (file_ >= 0) H5Fclose(file_);
    }
  }
  file_ = create_file(path, model.comm);
  write_model(file_, model, deck_text, deck_path);
  if (resume_step > 0) write_attr(file_, "first_step", resume_step + 1);
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
  start_xdmf();
}

void Hdf5Results::start_xdmf() {
  XdmfLayout layout = xdmf_layout(model_, path_);  // collective (the link count)
  if (model_.rank() == 0)
    xdmf_ = std::make_unique<XdmfSeries>(std::filesystem::path(path_).replace_extension(".xmf").string(),
                                         std::move(layout), steps_);
}

Hdf5Results::~Hdf5Results() { close(); }

void Hdf5Results::close() {
  if (file_ >= 0) H5Fclose(file_);
  file_ = -1;
}

void Hdf5Results::write_step(const SolutionView& s, const StepResult& r) {
  const Model& m = model_;
  const std::string name = step_name(r.step);
  if (H5Lexists(file_, name.c_str(), H5P_DEFAULT) > 0) H5Ldelete(file_, name.c_str(), H5P_DEFAULT);
  const hid_t g = make_group(file_, name.c_str());
  // Particle rows of u (the control node's rows are E, stored as an attribute).
  const hsize_t b = hsize_t(std::min(m.owned_begin(), m.n_particle_nodes));
  const hsize_t e = hsize_t(std::min(m.owned_end(), m.n_particle_nodes));
  write_rows(g, "u", hsize_t(m.n_particle_nodes), 6, b, e - b, s.u.data());
  hsize_t nl = 0;
  const hsize_t off = link_offset(m, &nl), cols = history_columns(m), ml = m.links.size();
  const std::vector<double> h = history_rows(m, s.history, cols);
  write_rows(g, "history", nl, cols, off, ml, h.data());
  // What the material says of each link, and its state: the facet fields.
  std::vector<double> damage(ml), stress(3 * ml), opening(ml), sliding(ml);
  std::vector<std::int8_t> broken(ml);
  for (size_t l = 0; l < ml; ++l) {
    damage[l] = s.damage(l);
    broken[l] = s.broken(l);
    opening[l] = s.opening(l);
    sliding[l] = s.sliding(l);
    for (int c = 0; c < 3; ++c) stress[3 * l + c] = s.links[l].stress[c];
  }
  write_rows(g, "damage", nl, kOneD, off, ml, damage.data());
  write_rows(g, "broken", nl, kOneD, off, ml, broken.data());
  write_rows(g, "opening", nl, kOneD, off, ml, opening.data());
  write_rows(g, "sliding", nl, kOneD, off, ml, sliding.data());
  write_rows(g, "stress", nl, 3, off, ml, stress.data());
  write_step_attrs(g, r);
  H5Gclose(g);

  for (const auto& f : step_fields()) {
    double row[6];
    for (int c = 0; c < f.components; ++c) row[c] = f.get(r, c);
    macro_row(file_, f, hsize_t(r.step), row);
  }
  // Only now is the step complete: readers trust /steps up to last_step.
  write_attr(file_, "last_step", r.step);
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
  while (!steps_.empty() && steps_.back() >= r.step) steps_.pop_back();
  steps_.push_back(r.step);
  if (xdmf_) xdmf_->add_step(r.step);
}

}  // namespace linkfem
