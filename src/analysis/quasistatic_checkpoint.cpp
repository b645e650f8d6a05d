#include "analysis/quasistatic_checkpoint.hpp"

#include <filesystem>
#include <unordered_map>

#include "output/hdf5_io.hpp"
#include "util/error.hpp"

namespace linkfem {

using namespace h5;

namespace {

// Version 2: the last two steps as groups of named attributes (the StepResult
// field table) instead of a packed array.
const std::string kFormat = "linkfem checkpoint 2";

/// This rank's rows of a PETSc vector.
std::vector<double> local_values(Vec v) {
  PetscInt n = 0;
  const PetscScalar* a;
  LF_PETSC(VecGetLocalSize(v, &n));
  LF_PETSC(VecGetArrayRead(v, &a));
  std::vector<double> out(a, a + n);
  LF_PETSC(VecRestoreArrayRead(v, &a));
  return out;
}

/// Closes what an error path left open in `f` (groups, datasets, attributes,
/// types): with objects open the MPI-IO driver keeps the file and its memory
/// after H5Fclose, so a refused checkpoint would leave both behind.
void close_objects(hid_t f) {
  const unsigned types = H5F_OBJ_DATASET | H5F_OBJ_GROUP | H5F_OBJ_DATATYPE | H5F_OBJ_ATTR;
  const ssize_t n = H5Fget_obj_count(f, types);
  std::vector<hid_t> ids(size_t(std::max<ssize_t>(n, 0)));
  if (n > 0) H5Fget_obj_ids(f, types, size_t(n), ids.data());
  for (const hid_t id : ids) {
    const H5I_type_t t = H5Iget_type(id);
    if (t == H5I_ATTR) H5Aclose(id);
    else if (t == H5I_DATATYPE) H5Tclose(id);
    else if (t == H5I_GROUP || t == H5I_DATASET) H5Oclose(id);
  }
}

}  // namespace

void write_checkpoint(const std::string& path, const CheckpointState& s, const std::string& deck_text) {
  const Model& m = s.model;
  const std::string tmp = path + ".tmp";
  const hid_t f = create_file(tmp, m.comm);
  try {
    write_attr(f, "format", std::string(kFormat));
    write_attr(f, "linkfem_version", std::string(LINKFEM_VERSION));
    write_attr(f, "deck_text", deck_text);
    const QuasiStaticProgress& p = s.progress;
    const hid_t pg = make_group(f, "progress");
    write_attr(pg, "step", p.step);
    write_attr(pg, "segment", long(p.segment));
    write_attr(pg, "easy", long(p.easy));
    write_attr(pg, "dissipation", long(p.dissipation));
    write_attr(pg, "eps_start", p.eps_start.data(), 6);
    const double reals[] = {p.lambda, p.factor, p.peak, p.tau0, p.tau_factor, p.dis_tau_prev};
    write_attr(pg, "lambda_factor_peak_tau0_taufactor_tauprev", reals, 6);
    for (const auto& [name, r] : {std::pair{"last", &p.last}, std::pair{"before_last", &p.before_last}}) {
      const hid_t g = make_group(pg, name);
      write_step_attrs(g, *r);
      H5Gclose(g);
    }
    H5Gclose(pg);

    // Unknowns: all node rows including the control node (last row).
    const hsize_t b = hsize_t(m.owned_begin()), e = hsize_t(m.owned_end()), nn = hsize_t(m.n_nodes());
    const hsize_t bp = std::min(b, hsize_t(m.n_particle_nodes)),
                  ep = std::min(e, hsize_t(m.n_particle_nodes));
    std::vector<std::int64_t> pi(m.local_particle.begin(), m.local_particle.begin() + long(ep - bp));
    const hid_t ng = make_group(f, "nodes");
    write_rows(ng, "particle_index", hsize_t(m.n_particle_nodes), kOneD, bp, ep - bp, pi.data());
    write_rows(ng, "x_committed", nn, 6, b, e - b, s.xc.data());
    write_rows(ng, "x_previous", nn, 6, b, e - b, s.xp.data());
    H5Gclose(ng);

    hsize_t nl = 0;
    const hsize_t off = link_offset(m, &nl), cols = history_columns(m);
    std::vector<std::int64_t> gid;
    for (const auto& l : m.links) gid.push_back(l.global_id);
    const std::vector<double> h = history_rows(m, s.history, cols);
    const hid_t lg = make_group(f, "links");
    write_rows(lg, "global_id", nl, kOneD, off, m.links.size(), gid.data());
    write_rows(lg, "history", nl, cols, off, m.links.size(), h.data());
    const std::vector<double> hp = history_rows(m, s.history, cols, true);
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

Checkpoint read_checkpoint(const std::string& path, const Model& m) {
  const hid_t f = open_file(path, m.comm, H5F_ACC_RDONLY);
  if (f < 0) throw InputError("--restart: cannot open '" + path + "' as an HDF5 file");
  try {
    Checkpoint c = read_checkpoint(f, path, m);
    H5Fclose(f);
    return c;
  } catch (...) {
    H5Fclose(f);
    throw;
  }
}

Checkpoint read_checkpoint(hid_t f, const std::string& path, const Model& m) {
  Checkpoint c;
  try {
    const std::string format = H5Aexists(f, "format") > 0 ? read_string_attr(f, "format") : "";
    if (format.rfind("linkfem checkpoint ", 0) == 0 && format != kFormat)
      throw InputError("--restart: '" + path + "' is a " + format + ", written by another linkfem version; this one "
                       "reads " + kFormat + " (run the deck again from the start)");
    if (format != kFormat)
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
    for (const auto& [name, r] : {std::pair{"last", &p.last}, std::pair{"before_last", &p.before_last}}) {
      const hid_t g = H5Gopen2(pg, name, H5P_DEFAULT);
      if (g < 0) throw std::runtime_error(std::string("HDF5: no group progress/") + name);
      *r = read_step_attrs(g);
      H5Gclose(g);
    }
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
      if (it == row_of_link.end() || m.links[l].material->history_size() > cols)
        throw InputError("--restart: link " + std::to_string(m.links[l].global_id) + " does not match '" +
                         path + "'");
      const double* h = hist.data() + (it->second - link_row0) * cols;
      c.history.insert(c.history.end(), h, h + m.links[l].material->history_size());
      if (has_previous) {
        const double* hp = hist_prev.data() + (it->second - link_row0) * cols;
        c.previous_history.insert(c.previous_history.end(), hp, hp + m.links[l].material->history_size());
      }
    }
  } catch (...) {
    close_objects(f);
    throw;
  }
  return c;
}


void write_checkpoint(const std::string& path, QuasiStaticSolver& solver, const std::string& deck_text) {
  const std::vector<double> xc = local_values(solver.committed_unknowns());
  const std::vector<double> xp = local_values(solver.previous_unknowns());
  write_checkpoint(path, CheckpointState{solver.model(), solver.progress(), xc, xp, solver.history()}, deck_text);
}

}  // namespace linkfem
