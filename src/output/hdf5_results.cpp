#include "output/hdf5_results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "elements/particle_link.hpp"
#include "elements/periodic_link.hpp"
#include "util/error.hpp"
#include "util/rank_prefix.hpp"

namespace linkfem {

namespace {

hid_t check(hid_t id, const char* what) {
  if (id < 0) throw std::runtime_error(std::string("HDF5: ") + what + " failed");
  return id;
}

template <class T>
hid_t h5type();
template <>
hid_t h5type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
hid_t h5type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}

/// Collective create of a file with the MPI-IO driver.
hid_t create_file(const std::string& path, MPI_Comm comm) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // we report failures ourselves
  const hid_t fapl = check(H5Pcreate(H5P_FILE_ACCESS), "property list");
  H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
  // The 1.8 format stores attributes over 64 KiB (a long deck text) densely.
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (f < 0) throw std::runtime_error("HDF5: cannot create '" + path + "'");
  return f;
}

hid_t open_file(const std::string& path, MPI_Comm comm, unsigned mode) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t fapl = check(H5Pcreate(H5P_FILE_ACCESS), "property list");
  H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
  const hid_t f = H5Fopen(path.c_str(), mode, fapl);
  H5Pclose(fapl);
  return f;
}

/// `cols` of a 1-D dataset (a 2-D one may have 0 columns: links without history).
constexpr hsize_t kOneD = ~hsize_t(0);

/// Collective: a rows × cols dataset (1-D when cols == kOneD); this rank writes
/// rows [row0, row0 + nrows) from `data` (row-major).
template <class T>
void write_rows(hid_t loc, const char* name, hsize_t rows, hsize_t cols, hsize_t row0, hsize_t nrows,
                const T* data) {
  const int nd = cols == kOneD ? 1 : 2;
  if (cols == kOneD) cols = 1;
  const hsize_t dims[2] = {rows, cols}, start[2] = {row0, 0}, count[2] = {nrows, cols};
  const hid_t space = check(H5Screate_simple(nd, dims, nullptr), "dataspace");
  const hid_t dset =
      check(H5Dcreate2(loc, name, h5type<T>(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name);
  const hid_t mem = check(H5Screate_simple(nd, count, nullptr), "dataspace");
  if (nrows == 0 || cols == 0) {
    H5Sselect_none(space);
    H5Sselect_none(mem);
  } else {
    H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  }
  const hid_t dxpl = check(H5Pcreate(H5P_DATASET_XFER), "transfer list");
  H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
  // An empty dataset (no links, or links without history) has nothing to write;
  // the test is the same on all ranks, so the collective call stays matched.
  const herr_t e = rows * cols == 0 ? 0 : H5Dwrite(dset, h5type<T>(), mem, space, dxpl, data);
  H5Pclose(dxpl);
  H5Sclose(mem);
  H5Dclose(dset);
  H5Sclose(space);
  if (e < 0) throw std::runtime_error(std::string("HDF5: writing ") + name + " failed");
}

/// Read a whole dataset (every rank, independently); `cols` gets the second
/// dimension (1 for a 1-D dataset).
/// Rows and columns of a dataset (columns 1 for a 1-D one).
void dataset_shape(hid_t loc, const char* name, hsize_t* rows, hsize_t* cols = nullptr) {
  const hid_t dset = H5Dopen2(loc, name, H5P_DEFAULT);
  if (dset < 0) throw std::runtime_error(std::string("HDF5: no dataset ") + name);
  const hid_t space = H5Dget_space(dset);
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  H5Dclose(dset);
  *rows = dims[0];
  if (cols) *cols = dims[1];
}

/// Rows [first, first + n) of a 1-D or 2-D dataset (independent read).
template <class T>
std::vector<T> read_rows(hid_t loc, const char* name, hsize_t first, hsize_t n) {
  const hid_t dset = H5Dopen2(loc, name, H5P_DEFAULT);
  if (dset < 0) throw std::runtime_error(std::string("HDF5: no dataset ") + name);
  const hid_t space = H5Dget_space(dset);
  const int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  if (first + n > dims[0]) {
    H5Sclose(space);
    H5Dclose(dset);
    throw std::runtime_error(std::string("HDF5: ") + name + " has fewer rows than expected");
  }
  std::vector<T> v(n * dims[1]);
  const hsize_t start[2] = {first, 0}, count[2] = {n, dims[1]};
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const hid_t mem = H5Screate_simple(rank, count, nullptr);
  const herr_t e = v.empty() ? 0 : H5Dread(dset, h5type<T>(), mem, space, H5P_DEFAULT, v.data());
  H5Sclose(mem);
  H5Sclose(space);
  H5Dclose(dset);
  if (e < 0) throw std::runtime_error(std::string("HDF5: reading ") + name + " failed");
  return v;
}

/// A whole dataset (rows × columns, row-major); its shape in rows and cols.
template <class T>
std::vector<T> read_all(hid_t loc, const char* name, hsize_t* rows = nullptr, hsize_t* cols = nullptr) {
  hsize_t r = 0, c = 1;
  dataset_shape(loc, name, &r, &c);
  if (rows) *rows = r;
  if (cols) *cols = c;
  return read_rows<T>(loc, name, 0, r);
}

template <class T>
void write_attr(hid_t loc, const char* name, const T* v, hsize_t n) {
  if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
  const hid_t space = check(H5Screate_simple(1, &n, nullptr), "dataspace");
  const hid_t a = check(H5Acreate2(loc, name, h5type<T>(), space, H5P_DEFAULT, H5P_DEFAULT), name);
  H5Awrite(a, h5type<T>(), v);
  H5Aclose(a);
  H5Sclose(space);
}
void write_attr(hid_t loc, const char* name, double v) {
  write_attr(loc, name, &v, 1);
}
void write_attr(hid_t loc, const char* name, long v) {
  const std::int64_t w = v;
  write_attr(loc, name, &w, 1);
}
void write_attr(hid_t loc, const char* name, const std::string& s) {
  if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, std::max<size_t>(1, s.size()));
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = check(H5Acreate2(loc, name, t, space, H5P_DEFAULT, H5P_DEFAULT), name);
  const std::string buf = s.empty() ? std::string(1, '\0') : s;
  H5Awrite(a, t, buf.data());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(t);
}

template <class T>
std::vector<T> read_attr(hid_t loc, const char* name) {
  const hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0) throw std::runtime_error(std::string("HDF5: no attribute ") + name);
  const hid_t space = H5Aget_space(a);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<T> v(size_t(std::max<hssize_t>(n, 0)));
  H5Aread(a, h5type<T>(), v.data());
  H5Sclose(space);
  H5Aclose(a);
  return v;
}

std::string read_string_attr(hid_t loc, const char* name) {
  const hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0) throw std::runtime_error(std::string("HDF5: no attribute ") + name);
  const hid_t t = H5Aget_type(a);
  std::string s(H5Tget_size(t), '\0');
  H5Aread(a, t, s.data());
  H5Tclose(t);
  H5Aclose(a);
  s.resize(std::strlen(s.c_str()));
  return s;
}

hid_t make_group(hid_t loc, const char* name) {
  return check(H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name);
}

/// The largest number of history variables of any material.
hsize_t history_columns(const Model& m) {
  size_t h = 0;
  for (const auto& [id, slot] : m.materials) h = std::max(h, slot.material->history_size());
  return hsize_t(h);
}

/// This rank's first row among all links (links are stored in rank order).
hsize_t link_offset(const Model& m, hsize_t* total) {
  long n = long(m.links.size()), tot = 0;
  const long off = sum_over_lower_ranks(n, m.comm);
  MPI_Allreduce(&n, &tot, 1, MPI_LONG, MPI_SUM, m.comm);
  *total = hsize_t(tot);
  return hsize_t(off);
}

/// Committed history of this rank's links (or the one committed a step
/// before), padded to `cols` columns with 0.
std::vector<double> history_rows(const Model& m, QuasiStaticSolver& solver, hsize_t cols, bool previous = false) {
  std::vector<double> h(m.links.size() * cols, 0.0);
  for (size_t l = 0; l < m.links.size(); ++l) {
    const double* c = previous ? solver.history().previous(l) : solver.history().committed(l);
    std::copy(c, c + solver.history().size(l), h.begin() + long(l * cols));
  }
  return h;
}

/// This rank's rows of a PETSc vector (6 per owned node).
std::vector<double> local_values(Vec v) {
  PetscInt n = 0;
  const PetscScalar* a;
  LF_PETSC(VecGetLocalSize(v, &n));
  LF_PETSC(VecGetArrayRead(v, &a));
  std::vector<double> out(a, a + n);
  LF_PETSC(VecRestoreArrayRead(v, &a));
  return out;
}

constexpr int kStepFields = 29;
void pack(const StepResult& r, double* v) {
  for (int i = 0; i < 6; ++i) v[i] = r.E[i], v[6 + i] = r.S[i], v[12 + i] = r.S_frame[i];
  const double rest[] = {r.E_load,           r.S_load,       r.w_ext,
                         r.w_stored,         r.dissipated,   double(r.n_damaged),
                         double(r.n_broken), double(r.step), double(r.segment),
                         r.increment,        double(r.dissipation_control)};
  std::copy(rest, rest + 11, v + 18);
}
StepResult unpack(const double* v) {
  StepResult r;
  for (int i = 0; i < 6; ++i) r.E[i] = v[i], r.S[i] = v[6 + i], r.S_frame[i] = v[12 + i];
  r.E_load = v[18], r.S_load = v[19], r.w_ext = v[20], r.w_stored = v[21], r.dissipated = v[22];
  r.n_damaged = long(v[23]), r.n_broken = long(v[24]), r.step = long(v[25]), r.segment = int(v[26]);
  // The last step's size and control: IMPL-EX's extrapolation ratio needs them.
  r.increment = v[27], r.dissipation_control = v[28] != 0;
  return r;
}

/// /macro datasets: one row per step, extendable.
struct MacroColumn {
  const char* name;
  hsize_t cols;
};
constexpr MacroColumn kMacro[] = {{"step", 1},   {"E", 6},     {"S", 6},         {"E_load", 1},
                                  {"S_load", 1}, {"w_ext", 1}, {"dissipated", 1}};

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
  H5Gclose(g);

  hsize_t nl = 0;
  const hsize_t off = link_offset(m, &nl), ml = m.links.size();
  std::vector<std::int64_t> gid, ends, nodes, shift, mat;
  std::vector<double> area, length;
  for (const auto& l : m.links) {
    const auto nd = l.element->nodes();
    gid.push_back(l.global_id);
    ends.insert(ends.end(), {m.particle(nd[0]), m.particle(nd[1])});
    nodes.insert(nodes.end(), {nd[0], nd[1]});
    Eigen::Vector3i k = Eigen::Vector3i::Zero();
    if (const auto* p = dynamic_cast<const PeriodicLink*>(l.element.get())) k = p->shift();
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
  for (const auto& c : kMacro) {
    const hsize_t dims[2] = {0, c.cols}, maxd[2] = {H5S_UNLIMITED, c.cols}, chunk[2] = {64, c.cols};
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
void macro_row(hid_t f, const MacroColumn& c, hsize_t rows, const double* row) {
  const std::string path = std::string("macro/") + c.name;
  const hid_t d = check(H5Dopen2(f, path.c_str(), H5P_DEFAULT), c.name);
  const hsize_t dims[2] = {rows, c.cols};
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
    const hsize_t start[2] = {rows - 1, 0}, count[2] = {1, c.cols};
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

}  // namespace

Hdf5Results::Hdf5Results(const Model& model, const std::string& path, const std::string& deck_text,
                         const std::string& deck_path, long resume_step)
    : model_(model) {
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
                 read_attr<std::int64_t>(file_, "last_step").at(0) >= resume_step;
        } catch (const std::runtime_error&) {
          same = false;
        }
      }
      if (same) {
        for (long s = resume_step + 1; H5Lexists(file_, step_name(s).c_str(), H5P_DEFAULT) > 0; ++s)
          H5Ldelete(file_, step_name(s).c_str(), H5P_DEFAULT);
        for (const auto& c : kMacro) macro_row(file_, c, hsize_t(resume_step), nullptr);
        write_attr(file_, "last_step", resume_step);
        write_attr(file_, "restarted_deck_text", deck_text);
        H5Fflush(file_, H5F_SCOPE_GLOBAL);
        return;
      }
      if (file_ >= 0) H5Fclose(file_);
    }
  }
  file_ = create_file(path, model.comm);
  write_model(file_, model, deck_text, deck_path);
  if (resume_step > 0) write_attr(file_, "first_step", resume_step + 1);
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
}

Hdf5Results::~Hdf5Results() {
  if (file_ >= 0) H5Fclose(file_);
}

void Hdf5Results::write_step(QuasiStaticSolver& solver, const StepResult& r) {
  const Model& m = model_;
  const std::string name = step_name(r.step);
  if (H5Lexists(file_, name.c_str(), H5P_DEFAULT) > 0) H5Ldelete(file_, name.c_str(), H5P_DEFAULT);
  const hid_t g = make_group(file_, name.c_str());
  // Particle rows of u (the control node's rows are E, stored as an attribute).
  const std::vector<double> u = local_values(solver.displacement());
  const hsize_t b = hsize_t(std::min(m.owned_begin(), m.n_particle_nodes));
  const hsize_t e = hsize_t(std::min(m.owned_end(), m.n_particle_nodes));
  write_rows(g, "u", hsize_t(m.n_particle_nodes), 6, b, e - b, u.data());
  hsize_t nl = 0;
  const hsize_t off = link_offset(m, &nl), cols = history_columns(m);
  const std::vector<double> h = history_rows(m, solver, cols);
  write_rows(g, "history", nl, cols, off, m.links.size(), h.data());
  write_attr(g, "step", r.step);
  write_attr(g, "segment", long(r.segment));
  write_attr(g, "E", r.E.data(), 6);
  write_attr(g, "S", r.S.data(), 6);
  write_attr(g, "E_load", r.E_load);
  write_attr(g, "S_load", r.S_load);
  write_attr(g, "w_ext", r.w_ext);
  write_attr(g, "dissipated", r.dissipated);
  H5Gclose(g);

  const double step = double(r.step);
  const double* rows[] = {&step, r.E.data(), r.S.data(), &r.E_load, &r.S_load, &r.w_ext, &r.dissipated};
  for (size_t i = 0; i < std::size(kMacro); ++i) macro_row(file_, kMacro[i], hsize_t(r.step), rows[i]);
  // Only now is the step complete: readers trust /steps up to last_step.
  write_attr(file_, "last_step", r.step);
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
}

void write_checkpoint(const std::string& path, QuasiStaticSolver& solver, const std::string& deck_text) {
  const Model& m = solver.model();
  const std::string tmp = path + ".tmp";
  const hid_t f = create_file(tmp, m.comm);
  try {
    write_attr(f, "format", std::string("linkfem checkpoint 1"));
    write_attr(f, "linkfem_version", std::string(LINKFEM_VERSION));
    write_attr(f, "deck_text", deck_text);
    const QuasiStaticProgress& p = solver.progress();
    const hid_t pg = make_group(f, "progress");
    write_attr(pg, "step", p.step);
    write_attr(pg, "segment", long(p.segment));
    write_attr(pg, "easy", long(p.easy));
    write_attr(pg, "dissipation", long(p.dissipation));
    write_attr(pg, "eps_start", p.eps_start.data(), 6);
    const double reals[] = {p.lambda, p.factor, p.peak, p.tau0, p.tau_factor, p.dis_tau_prev};
    write_attr(pg, "lambda_factor_peak_tau0_taufactor_tauprev", reals, 6);
    double last[kStepFields], before[kStepFields];
    pack(p.last, last);
    pack(p.before_last, before);
    write_attr(pg, "last", last, kStepFields);
    write_attr(pg, "before_last", before, kStepFields);
    H5Gclose(pg);

    // Unknowns: all node rows including the control node (last row).
    const hsize_t b = hsize_t(m.owned_begin()), e = hsize_t(m.owned_end()), nn = hsize_t(m.n_nodes());
    const std::vector<double> xc = local_values(solver.committed_unknowns());
    const std::vector<double> xp = local_values(solver.previous_unknowns());
    const hsize_t bp = std::min(b, hsize_t(m.n_particle_nodes)),
                  ep = std::min(e, hsize_t(m.n_particle_nodes));
    std::vector<std::int64_t> pi(m.local_particle.begin(), m.local_particle.begin() + long(ep - bp));
    const hid_t ng = make_group(f, "nodes");
    write_rows(ng, "particle_index", hsize_t(m.n_particle_nodes), kOneD, bp, ep - bp, pi.data());
    write_rows(ng, "x_committed", nn, 6, b, e - b, xc.data());
    write_rows(ng, "x_previous", nn, 6, b, e - b, xp.data());
    H5Gclose(ng);

    hsize_t nl = 0;
    const hsize_t off = link_offset(m, &nl), cols = history_columns(m);
    std::vector<std::int64_t> gid;
    for (const auto& l : m.links) gid.push_back(l.global_id);
    const std::vector<double> h = history_rows(m, solver, cols);
    const hid_t lg = make_group(f, "links");
    write_rows(lg, "global_id", nl, kOneD, off, m.links.size(), gid.data());
    write_rows(lg, "history", nl, cols, off, m.links.size(), h.data());
    const std::vector<double> hp = history_rows(m, solver, cols, true);
    write_rows(lg, "history_previous", nl, cols, off, m.links.size(), hp.data());
    H5Gclose(lg);
  } catch (...) {
    H5Fclose(f);
    throw;
  }
  if (H5Fclose(f) < 0) throw std::runtime_error("HDF5: closing '" + tmp + "' failed");
  // The complete file replaces the previous checkpoint in one step (rename is
  // atomic): a crash before this line leaves the old checkpoint as it was.
  MPI_Barrier(m.comm);
  int ok = 1;
  if (m.rank() == 0) {
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    ok = !ec;
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, m.comm);
  if (!ok) throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "'");
}

Checkpoint read_checkpoint(const std::string& path, const Model& m, QuasiStaticSolver& solver) {
  const hid_t f = open_file(path, m.comm, H5F_ACC_RDONLY);
  if (f < 0) throw InputError("--restart: cannot open '" + path + "' as an HDF5 file");
  Checkpoint c;
  try {
    if (H5Aexists(f, "format") <= 0 || read_string_attr(f, "format") != "linkfem checkpoint 1")
      throw InputError("--restart: '" + path +
                       "' is not a linkfem checkpoint (expected the checkpoint.h5 of a "
                       "quasistatic run)");
    c.deck_text = read_string_attr(f, "deck_text");
    const hid_t pg = H5Gopen2(f, "progress", H5P_DEFAULT);
    QuasiStaticProgress& p = c.progress;
    p.step = long(read_attr<std::int64_t>(pg, "step").at(0));
    p.segment = size_t(read_attr<std::int64_t>(pg, "segment").at(0));
    p.easy = int(read_attr<std::int64_t>(pg, "easy").at(0));
    p.dissipation = read_attr<std::int64_t>(pg, "dissipation").at(0) != 0;
    const auto es = read_attr<double>(pg, "eps_start");
    for (int i = 0; i < 6; ++i) p.eps_start[i] = es.at(i);
    const auto r = read_attr<double>(pg, "lambda_factor_peak_tau0_taufactor_tauprev");
    p.lambda = r.at(0), p.factor = r.at(1), p.peak = r.at(2), p.tau0 = r.at(3), p.tau_factor = r.at(4),
    p.dis_tau_prev = r.at(5);
    const auto last = read_attr<double>(pg, "last"), before = read_attr<double>(pg, "before_last");
    if (last.size() != kStepFields || before.size() != kStepFields) throw std::runtime_error("bad progress");
    p.last = unpack(last.data());
    p.before_last = unpack(before.data());
    H5Gclose(pg);

    hsize_t np = 0, nn = 0, nl = 0, cols = 0;
    dataset_shape(f, "nodes/particle_index", &np);
    dataset_shape(f, "nodes/x_committed", &nn);
    dataset_shape(f, "links/history", &nl, &cols);
    hsize_t total = 0;
    const hsize_t off = link_offset(m, &total);
    if (np != hsize_t(m.n_particle_nodes) || nn != np + 1 || nl != total)
      throw InputError("--restart: '" + path + "' holds a model of " + std::to_string(np) +
                       " particles and " + std::to_string(nl) + " links; this deck gives " +
                       std::to_string(m.n_particle_nodes) + " particles and " + std::to_string(total) +
                       " links");
    // Written by a run with the same partition (the same deck on as many
    // ranks), this rank's rows are its own block: read only those. Otherwise
    // every rank reads the whole checkpoint and picks its particles and links.
    const hsize_t b = hsize_t(m.owned_begin()), e = hsize_t(m.owned_end()), ep = std::min(e, np);
    std::vector<std::int64_t> pi = read_rows<std::int64_t>(f, "nodes/particle_index", b, ep - b);
    std::vector<std::int64_t> gid = read_rows<std::int64_t>(f, "links/global_id", off, m.links.size());
    int same = 1;
    for (hsize_t n = b; n < ep && same; ++n) same = pi[n - b] == m.particle(Index(n));
    for (size_t l = 0; l < m.links.size() && same; ++l) same = gid[l] == m.links[l].global_id;
    MPI_Allreduce(MPI_IN_PLACE, &same, 1, MPI_INT, MPI_MIN, m.comm);
    hsize_t node_row0 = b, link_row0 = off;
    std::vector<double> xc, xp, hist, hist_prev;
    // The history a step before the last: IMPL-EX extrapolates from it (older
    // checkpoints lack it; an implicit run does not need it).
    const bool has_previous = H5Lexists(f, "links/history_previous", H5P_DEFAULT) > 0;
    c.own_rows_only = same;
    if (same) {
      xc = read_rows<double>(f, "nodes/x_committed", b, e - b);
      xp = read_rows<double>(f, "nodes/x_previous", b, e - b);
      hist = read_rows<double>(f, "links/history", off, m.links.size());
      if (has_previous) hist_prev = read_rows<double>(f, "links/history_previous", off, m.links.size());
    } else {
      node_row0 = link_row0 = 0;
      pi = read_all<std::int64_t>(f, "nodes/particle_index");
      gid = read_all<std::int64_t>(f, "links/global_id");
      xc = read_all<double>(f, "nodes/x_committed");
      xp = read_all<double>(f, "nodes/x_previous");
      hist = read_all<double>(f, "links/history");
      if (has_previous) hist_prev = read_all<double>(f, "links/history_previous");
    }
    std::unordered_map<std::int64_t, size_t> row_of_particle, row_of_link;
    for (size_t i = 0; i < pi.size(); ++i) row_of_particle[pi[i]] = node_row0 + i;
    for (size_t i = 0; i < gid.size(); ++i) row_of_link[gid[i]] = link_row0 + i;
    for (Index n = m.owned_begin(); n < m.owned_end(); ++n) {
      size_t row = size_t(np);  // the control node
      if (n < m.n_particle_nodes) {
        const auto it = row_of_particle.find(m.particle(n));
        if (it == row_of_particle.end())
          throw InputError("--restart: particle " + std::to_string(m.particle(n)) + " is not in '" +
                           path + "'");
        row = it->second;
      }
      row -= node_row0;
      c.xc.insert(c.xc.end(), xc.begin() + long(6 * row), xc.begin() + long(6 * row + 6));
      c.xp.insert(c.xp.end(), xp.begin() + long(6 * row), xp.begin() + long(6 * row + 6));
    }
    for (size_t l = 0; l < m.links.size(); ++l) {
      const auto it = row_of_link.find(m.links[l].global_id);
      if (it == row_of_link.end() || solver.history().size(l) > cols)
        throw InputError("--restart: link " + std::to_string(m.links[l].global_id) + " does not match '" +
                         path + "'");
      const double* h = hist.data() + (it->second - link_row0) * cols;
      c.history.insert(c.history.end(), h, h + solver.history().size(l));
      if (has_previous) {
        const double* hp = hist_prev.data() + (it->second - link_row0) * cols;
        c.previous_history.insert(c.previous_history.end(), hp, hp + solver.history().size(l));
      }
    }
  } catch (...) {
    H5Fclose(f);
    throw;
  }
  H5Fclose(f);
  return c;
}

}  // namespace linkfem
