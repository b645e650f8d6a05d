// HDF5 results and checkpoints: what is written is what the solver holds (read
// back with the plain HDF5 API), a checkpoint round trip restores the state
// exactly, a restored solver continues like an uninterrupted one, and a failed
// checkpoint write leaves the previous checkpoint intact.
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/quasistatic.hpp"
#include "analysis/quasistatic_checkpoint.hpp"
#include "analysis/quasistatic_load.hpp"
#include "analysis/quasistatic_solution.hpp"
#include "elements/particle_link.hpp"
#include "model/build_model.hpp"
#include "output/hdf5_results.hpp"
#include "petsc_test_main.hpp"
#include "temp_paths.hpp"

namespace linkfem {
namespace {

namespace fs = std::filesystem;

const char* kDeck =
    "Analysis quasistatic\n"
    "Packing file \"p.txt\"\n"
    "Links ratio 1.05 material 1\n"
    "Material 1 LinkDamagePlastic kn 1.0 ks 0.25 eps0 1e-4 epsf 5e-4 c0 1e-2\n";

ModelInput input() {
  std::ifstream f(std::string(LINKFEM_TEST_DATA) + "/yade_N100_s1.txt");
  std::stringstream s;
  s << f.rdbuf();
  return test::model_input_from_text(kDeck, {{"p.txt", s.str()}});
}

/// Tension into the first damage, before the peak (eps0 = 1e-4 on the links,
/// the peak near 4.8e-4): 4 steps to 3.2e-4.
std::vector<LoadSegment> segments() {
  const auto recs = tokenize_deck("Load uniaxial direction 1 0 0 strain 3.2e-4 steps 4\n", "t.in");
  return parse_load_records(recs, SourceLoc{});
}

fs::path temp_dir(const char* name) {
  const fs::path d = linkfem::test::temp_path(std::string("linkfem_test_hdf5_") + name);
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) {
    fs::remove_all(d);
    fs::create_directories(d);
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  return d;
}

std::vector<double> read_doubles(hid_t f, const char* name) {
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  EXPECT_GE(d, 0) << name;
  const hid_t s = H5Dget_space(d);
  std::vector<double> v(size_t(H5Sget_simple_extent_npoints(s)));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(s);
  H5Dclose(d);
  return v;
}

std::vector<long long> read_ints(hid_t f, const char* name) {
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  EXPECT_GE(d, 0) << name;
  const hid_t s = H5Dget_space(d);
  std::vector<long long> v(size_t(H5Sget_simple_extent_npoints(s)));
  H5Dread(d, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(s);
  H5Dclose(d);
  return v;
}

std::vector<double> local(Vec v) {
  PetscInt n;
  const PetscScalar* a;
  VecGetLocalSize(v, &n);
  VecGetArrayRead(v, &a);
  std::vector<double> out(a, a + n);
  VecRestoreArrayRead(v, &a);
  return out;
}

struct Stop {};

TEST(Hdf5Results, FileHoldsTheSolverState) {
  const ModelInput in = input();
  Model m = build_model(in, PETSC_COMM_WORLD);
  int size = 1;
  MPI_Comm_size(m.comm, &size);
  if (size > 1) GTEST_SKIP() << "reads back serially";
  const fs::path dir = temp_dir("results");
  const std::string path = (dir / "results.h5").string();
  QuasiStaticSolver solver(m, {});
  std::vector<StepResult> steps;
  std::vector<double> u3, h3;
  {
    Hdf5Results h5(m, path, kDeck, "test.in");
    solver.run(
        segments(),
        [&](const StepResult& r) {
          CommittedSolution sol;
          sol.capture(solver);
          h5.write_step(sol.view(), r);
          steps.push_back(r);
          if (r.step == 3) {
            u3 = local(solver.displacement());
            h3 = solver.history().committed_data();
          }
        },
        nullptr);
  }
  ASSERT_EQ(steps.size(), 4u);
  ASSERT_GT(steps.back().n_damaged, 0);  // the history columns are not all zero

  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  // u of step 3: the particle rows of the solver's vector, bit for bit.
  const auto u = read_doubles(f, "steps/000003/u");
  ASSERT_EQ(u.size(), size_t(6 * m.n_particle_nodes));
  for (size_t i = 0; i < u.size(); ++i) ASSERT_EQ(u[i], u3[i]) << i;
  // History of step 3, in link order (one rank), LinkDamagePlastic's 5 columns.
  const auto h = read_doubles(f, "steps/000003/history");
  ASSERT_EQ(h.size(), 5 * m.links.size());
  ASSERT_EQ(h3.size(), 5 * m.links.size());
  for (size_t i = 0; i < h.size(); ++i) ASSERT_EQ(h[i], h3[i]) << i;
  // Macroscopic rows equal the StepResults.
  const auto E = read_doubles(f, "macro/E"), S = read_doubles(f, "macro/S"),
             st = read_doubles(f, "macro/step");
  ASSERT_EQ(E.size(), 24u);
  for (int s = 0; s < 4; ++s) {
    EXPECT_EQ(st[s], double(s + 1));
    for (int c = 0; c < 6; ++c) {
      EXPECT_EQ(E[6 * s + c], steps[s].E[c]);
      EXPECT_EQ(S[6 * s + c], steps[s].S[c]);
    }
  }
  // The model: node order, link ids, geometry against the elements.
  const auto pi = read_ints(f, "nodes/particle_index");
  for (Index n = 0; n < m.n_particle_nodes; ++n) EXPECT_EQ(pi[n], m.particle(n));
  const auto gid = read_ints(f, "links/global_id");
  const auto area = read_doubles(f, "links/area"), len = read_doubles(f, "links/length");
  const auto shift = read_ints(f, "links/shift"), nodes = read_ints(f, "links/nodes");
  for (size_t l = 0; l < m.links.size(); ++l) {
    EXPECT_EQ(gid[l], m.links[l].global_id);
    EXPECT_EQ(area[l], m.links[l].element->link().area());
    // Length from the node positions and the image shift (independent of the element).
    const Vec3 k(double(shift[3 * l]), double(shift[3 * l + 1]), double(shift[3 * l + 2]));
    const Vec3 d = m.x(nodes[2 * l + 1]) + k.cwiseProduct(m.cell) - m.x(nodes[2 * l]);
    EXPECT_NEAR(len[l], d.norm(), 1e-12 * m.cell.maxCoeff());
  }
  long long last = 0;
  const hid_t a = H5Aopen(f, "last_step", H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_LLONG, &last);
  H5Aclose(a);
  EXPECT_EQ(last, 4);
  H5Fclose(f);
}

void expect_restart_continues_like_an_uninterrupted_run(const QuasiStaticSettings& settings, const char* name) {
  const ModelInput in = input();
  Model m = build_model(in, PETSC_COMM_WORLD);
  const fs::path dir = temp_dir(name);
  const std::string path = (dir / "checkpoint.h5").string();

  std::vector<StepResult> full;
  {
    QuasiStaticSolver s(m, settings);
    s.run(
        segments(), [&](const StepResult& r) { full.push_back(r); }, nullptr);
  }
  std::vector<double> xc, xp, hist, hist_prev;
  {
    QuasiStaticSolver s(m, settings);
    try {
      s.run(
          segments(),
          [&](const StepResult& r) {
            if (r.step == 2) {
              write_checkpoint(path, s, kDeck);
              xc = local(s.committed_unknowns());
              xp = local(s.previous_unknowns());
              hist = s.history().committed_data();
              hist_prev = s.history().previous_data();
              throw Stop{};
            }
          },
          nullptr);
    } catch (const Stop&) {
    }
  }
  QuasiStaticSolver s(m, settings);
  const Checkpoint c = read_checkpoint(path, m);
  EXPECT_EQ(c.deck_text, kDeck);
  EXPECT_EQ(c.progress.step, 2);
  EXPECT_EQ(c.progress.last.step, 2);
  EXPECT_EQ(c.progress.before_last.step, 1);
  EXPECT_EQ(c.progress.last.S[0], full[1].S[0]);
  EXPECT_EQ(c.xc, xc);
  EXPECT_EQ(c.xp, xp);
  EXPECT_EQ(c.history, hist);
  EXPECT_EQ(c.previous_history, hist_prev);
  s.restore(c.progress, c.xc, c.xp, c.history, c.previous_history);
  std::vector<StepResult> rest;
  s.run(
      segments(), [&](const StepResult& r) { rest.push_back(r); }, nullptr);
  ASSERT_GE(full.size(), 4u);  // 4 nominal steps, more where IMPL-EX cut them
  ASSERT_EQ(rest.size(), full.size() - 2);
  for (size_t i = 0; i < rest.size(); ++i) {
    const StepResult& a = rest[i];
    const StepResult& b = full[2 + i];
    EXPECT_EQ(a.step, b.step);
    // To the linear solver's tolerance: the restarted run sets its
    // preconditioner up afresh where the uninterrupted one keeps an older one.
    EXPECT_NEAR((a.S - b.S).norm(), 0.0, 1e-9 * b.S.norm());
    EXPECT_NEAR((a.E - b.E).norm(), 0.0, 1e-9 * b.E.norm());
    EXPECT_NEAR(a.w_ext, b.w_ext, 1e-9 * b.w_ext);
    EXPECT_EQ(a.n_damaged, b.n_damaged);
  }
}

TEST(Hdf5Checkpoint, RestartContinuesLikeAnUninterruptedRun) {
  expect_restart_continues_like_an_uninterrupted_run({}, "restart");
}

// IMPL-EX extrapolates from the last two committed histories: without the
// second one in the checkpoint the restarted steps would differ.
TEST(Hdf5Checkpoint, ImplexRestartContinuesLikeAnUninterruptedRun) {
  QuasiStaticSettings s;
  s.integration = Integration::Implex;
  expect_restart_continues_like_an_uninterrupted_run(s, "restart_implex");
}

TEST(Hdf5Checkpoint, FailedWriteKeepsThePreviousCheckpoint) {
  const ModelInput in = input();
  Model m = build_model(in, PETSC_COMM_WORLD);
  const fs::path dir = temp_dir("crash");
  const std::string path = (dir / "checkpoint.h5").string();
  QuasiStaticSolver s(m, {});
  int rank = 0;
  MPI_Comm_rank(m.comm, &rank);
  s.run(
      segments(),
      [&](const StepResult& r) {
        if (r.step == 2) write_checkpoint(path, s, kDeck);
        if (r.step == 3) {
          // The temporary file cannot be created (a folder is in its place): the
          // write fails, as a crash before the rename would.
          if (rank == 0) fs::create_directories(path + ".tmp");
          MPI_Barrier(m.comm);
          EXPECT_ANY_THROW(write_checkpoint(path, s, kDeck));
        }
      },
      nullptr);
  const Checkpoint c = read_checkpoint(path, m);
  EXPECT_EQ(c.progress.step, 2);
}

TEST(Hdf5Checkpoint, RefusesAFileThatIsNotACheckpoint) {
  const ModelInput in = input();
  Model m = build_model(in, PETSC_COMM_WORLD);
  const fs::path dir = temp_dir("refuse");
  { Hdf5Results r(m, (dir / "results.h5").string(), kDeck, "test.in"); }
  try {
    read_checkpoint((dir / "results.h5").string(), m);
    FAIL() << "a results file was read as a checkpoint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a linkfem checkpoint"), std::string::npos) << e.what();
  }
}

// A checkpoint damaged inside a group (here: progress/step deleted) is refused
// with the group open; the reader must close it, else the MPI-IO driver keeps
// the file open, with its memory, after the refusal.
TEST(Hdf5Checkpoint, RefusedCheckpointLeavesNoFileOpen) {
  int size = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size > 1) GTEST_SKIP() << "damages the file serially";
  const ModelInput in = input();
  Model m = build_model(in, PETSC_COMM_WORLD);
  const fs::path dir = temp_dir("damaged");
  const std::string path = (dir / "checkpoint.h5").string();
  QuasiStaticSolver s(m, {});
  s.run(segments(), [](const StepResult&) {}, nullptr);
  write_checkpoint(path, s, kDeck);
  {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t g = H5Gopen2(f, "progress", H5P_DEFAULT);
    ASSERT_GE(H5Adelete(g, "step"), 0);
    H5Gclose(g);
    H5Fclose(f);
  }
  ASSERT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE), 0);
  EXPECT_ANY_THROW(read_checkpoint(path, m));
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE), 0) << "the refused checkpoint is still open";
}

}  // namespace
}  // namespace linkfem

namespace linkfem {
namespace {

TEST(Hdf5Results, KeepsADeckTextLongerThanACompactAttribute) {
  // Decks with Particle records run to megabytes; HDF5's compact attributes stop at 64 KiB.
  const ModelInput in = input();
  Model m = build_model(in, PETSC_COMM_WORLD);
  const fs::path dir = temp_dir("long_deck");
  std::string text;
  for (int i = 0; text.size() < 300000; ++i) text += "# line " + std::to_string(i) + "\n";
  { Hdf5Results r(m, (dir / "results.h5").string(), text, "test.in"); }
  const hid_t f = H5Fopen((dir / "results.h5").string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t a = H5Aopen(f, "deck_text", H5P_DEFAULT);
  ASSERT_GE(a, 0);
  const hid_t t = H5Aget_type(a);
  std::string back(H5Tget_size(t), '\0');
  H5Aread(a, t, back.data());
  H5Tclose(t);
  H5Aclose(a);
  H5Fclose(f);
  EXPECT_EQ(back, text);
}

}  // namespace
}  // namespace linkfem
