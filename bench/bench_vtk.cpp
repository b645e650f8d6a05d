// The cost of one step's VTK output (particles and facets) in each encoding,
// on a real cell of `packing` with a synthetic solution (an affine
// displacement, link strains and stresses of full-precision values, a third
// of the links damaged): seconds per write and bytes on disk. No solve.
// usage: linkfem_bench_vtk PACKING OUTDIR [repeats]
#include <petscsys.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>

#include "app/collective_io.hpp"
#include "deck/record.hpp"
#include "fem/history.hpp"
#include "model/build_model.hpp"
#include "model/model_input.hpp"
#include "output/vtk_writer.hpp"

using namespace linkfem;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  if (argc < 3) {
    std::fprintf(stderr, "usage: linkfem_bench_vtk PACKING OUTDIR [repeats]\n");
    return 2;
  }
  const std::string packing = fs::absolute(argv[1]).string(), dir = argv[2];
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 1;
  Deck deck;
  deck.path = "bench.in";
  deck.text = "Analysis quasistatic\nPacking file \"" + packing +
              "\"\nLinks ratio 1.05 material 1\n"
              "Material 1 LinkDamagePlastic kn 1.0 ks 0.25 eps0 1e-4 epsf 5e-4 c0 1e-2\n"
              "Load uniaxial direction 1 0 0 strain 1e-3 steps 1\n";
  deck.records = tokenize_deck(deck.text, deck.path);
  const TextFileReader reader = [](const std::string& path, const SourceLoc& where) {
    return read_file_collective(path, where, size_t(1) << 32, PETSC_COMM_SELF);
  };
  const auto t0 = std::chrono::steady_clock::now();
  const Model m = build_model(read_model_input(deck, reader), PETSC_COMM_WORLD);
  HistoryStore h(m);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> uni(0, 1);
  std::vector<LinkResult> links(m.links.size());
  std::vector<double>& committed = h.committed_data();
  for (size_t l = 0; l < m.links.size(); ++l) {
    links[l] = {Vec3(uni(rng), uni(rng), uni(rng)) * 1e-3, Vec3(uni(rng), uni(rng), uni(rng)) * 1e-4};
    if (uni(rng) > 1.0 / 3) continue;
    double* c = committed.data() + (h.committed(l) - committed.data());
    for (size_t k = 0; k < h.size(l); ++k) c[k] = uni(rng);
  }
  std::vector<double> u;
  for (Index n = m.owned_begin(); n < m.owned_end(); ++n)
    for (int c = 0; c < 6; ++c) u.push_back(n < m.n_particle_nodes ? 1e-3 * m.x(n)[c % 3] * (c < 3) + 1e-6 * uni(rng) : 0);
  const SolutionView view{m, u, h, links};
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf("%ld particles, %zu links (this rank), model %.1f s\n%-6s %10s %10s %10s\n", long(m.n_particle_nodes),
                m.links.size(), setup, "format", "seconds", "MB", "MB/s");
  for (const auto& [name, enc] : {std::pair{"ascii", VtkEncoding::Ascii}, std::pair{"raw", VtkEncoding::Raw},
                                  std::pair{"zlib", VtkEncoding::Zlib}}) {
    const std::string out = (fs::path(dir) / name).string();
    VtkSeries series(m, out, rank == 0, enc);
    double best = 1e300;
    for (int k = 0; k < repeats; ++k) {
      MPI_Barrier(PETSC_COMM_WORLD);
      const auto t = std::chrono::steady_clock::now();
      series.write(view, 1);
      MPI_Barrier(PETSC_COMM_WORLD);
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count());
    }
    if (rank == 0) {
      double bytes = 0;
      for (const auto& e : fs::directory_iterator(fs::path(out) / "vtk")) bytes += double(fs::file_size(e.path()));
      std::printf("%-6s %10.2f %10.1f %10.1f\n", name, best, bytes / 1e6, bytes / 1e6 / best);
    }
  }
  PetscFinalize();
  return 0;
}
