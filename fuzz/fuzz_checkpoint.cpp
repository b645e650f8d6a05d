// libFuzzer target over the restart reader (read_checkpoint): a real
// checkpoint.h5 of a small quasi-static run is written once at start-up; each
// input then says how to damage it, or is a whole file itself:
//   byte 0 % 4 == 0: the rest of the input is the file;
//             == 1: the checkpoint cut to (u32 of bytes 1-4) % size bytes;
//             == 2: the checkpoint with one bit flipped per 4 further bytes
//                   (u32 % (8 size): the bit);
//             == 3: the checkpoint with (u32 position, byte value) pairs
//                   written over it.
// Besides crashes, hangs and sanitizer reports it aborts when the reader lets
// anything out but InputError or std::runtime_error (e.g. std::bad_alloc from a
// size read from the file, or std::out_of_range), or when it accepts a file
// whose restored unknowns are not finite. A damaged value that stays finite
// (a flipped low mantissa bit) cannot be told from a real one without a
// checksum in the file; it is not counted as a failure. It also aborts when
// the reader leaves an HDF5 object of the file open.
// Each file is read from memory (HDF5's core driver, no file per input) by the
// reader's own checks, read_checkpoint(hid_t, ...): only the open differs from
// a restart's.
#include <hdf5.h>
#include <petscsys.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/quasistatic.hpp"
#include "analysis/quasistatic_checkpoint.hpp"
#include "analysis/quasistatic_load.hpp"
#include "deck/record.hpp"
#include "model/build_model.hpp"
#include "model/model_input.hpp"

namespace {

using namespace linkfem;

[[noreturn]] void broken(const std::string& why) {
  std::fprintf(stderr, "fuzz_checkpoint: %s\n", why.c_str());
  std::abort();
}

/// A 3×3×3 simple cubic cell of touching spheres with the damage-plastic link:
/// small, so that one read is cheap, and with history in every link.
std::string deck_text() {
  std::ostringstream d;
  d << "Analysis quasistatic\nCell 6\n";
  int k = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int l = 0; l < 3; ++l)
        d << "Particle " << k++ << " coords " << 2 * i + 1 << " " << 2 * j + 1 << " " << 2 * l + 1 << " radius 1\n";
  d << "Links ratio 1.001 material 1\n"
       "Material 1 LinkDamagePlastic kn 1.0 ks 0.25 eps0 1e-4 epsf 5e-4 c0 1e-2\n";
  return d.str();
}

struct World {
  std::string deck;
  std::unique_ptr<Model> model;
  std::unique_ptr<QuasiStaticSolver> solver;
  std::vector<std::uint8_t> image;  // the intact checkpoint
};

World* world = nullptr;

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(f), {});
}

std::uint32_t u32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

/// `bytes` opened read-only as an HDF5 file in memory (the core driver, no
/// backing store): the same reader as a file on disk, without the MPI-IO open
/// and close of a file per input; < 0 when HDF5 cannot open it.
hid_t open_image(const std::vector<std::uint8_t>& bytes) {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_core(fapl, 1 << 16, 0);
  // An empty image means "open the named file"; that name is never on disk.
  if (!bytes.empty()) H5Pset_file_image(fapl, const_cast<std::uint8_t*>(bytes.data()), bytes.size());
  const hid_t f = H5Fopen("fuzz_checkpoint-image-not-on-disk.h5", H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
  if (PetscInitializeNoArguments() != 0) broken("PetscInitialize failed");
  // HDF5 keeps freed blocks of one kind for reuse up to a limit per kind; the
  // metadata cache it allocates at each open is larger than that limit, so
  // each input would map and fault in fresh pages for it (a third of the
  // time). Without limits HDF5 reuses the block; the reader's own allocations
  // are unaffected.
  H5set_free_list_limits(-1, -1, -1, -1, -1, -1);
  world = new World;
  World& w = *world;
  const char* tmp = std::getenv("TMPDIR");
  const std::filesystem::path dir =
      std::filesystem::path(tmp ? tmp : "/tmp") / ("fuzz_checkpoint." + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  w.deck = deck_text();
  Deck deck;
  deck.path = "fuzz.in";
  deck.text = w.deck;
  deck.records = tokenize_deck(deck.text, deck.path);
  const ModelInput in = read_model_input(deck, [](const std::string&, const SourceLoc&) { return std::string(); });
  w.model = std::make_unique<Model>(build_model(in, PETSC_COMM_WORLD));
  w.solver = std::make_unique<QuasiStaticSolver>(*w.model, QuasiStaticSettings{});
  const auto load = tokenize_deck("Load uniaxial direction 1 0 0 strain 2e-4 steps 2\n", "load.in");
  const std::string seed = (dir / "checkpoint.h5").string();
  w.solver->run(parse_load_records(load, SourceLoc{}), [](const StepResult&) {}, nullptr);
  write_checkpoint(seed, *w.solver, w.deck);
  w.image = read_bytes(seed);
  if (w.image.empty()) broken("the seed checkpoint is empty");
  // The intact file must read back, from disk and as an image: otherwise every
  // input would be "refused".
  read_checkpoint(seed, *w.model);
  const hid_t f = open_image(w.image);
  if (f < 0) broken("the intact checkpoint does not open as an image");
  read_checkpoint(f, seed, *w.model);
  H5Fclose(f);
  // The intact file as a whole-file seed (mode 0), for run.sh's seed folder.
  if (const char* seeds = std::getenv("LINKFEM_FUZZ_SEEDS")) {
    std::ofstream f(std::filesystem::path(seeds) / "mode0_intact", std::ios::binary);
    f.put(0);
    f.write(reinterpret_cast<const char*>(w.image.data()), std::streamsize(w.image.size()));
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  World& w = *world;
  std::vector<std::uint8_t> file;
  const int mode = size > 0 ? data[0] % 4 : 0;
  const std::uint8_t* p = size > 0 ? data + 1 : data;
  const std::size_t n = size > 0 ? size - 1 : 0;
  const std::size_t len = w.image.size();
  if (mode == 0) {
    file.assign(p, p + n);
  } else if (mode == 1) {
    file = w.image;
    file.resize(n >= 4 ? u32(p) % len : len / 2);
  } else if (mode == 2) {
    file = w.image;
    for (std::size_t k = 0; k + 4 <= n; k += 4) {
      const std::uint64_t bit = u32(p + k) % (8 * std::uint64_t(len));
      file[bit / 8] ^= std::uint8_t(1u << (bit % 8));
    }
  } else {
    file = w.image;
    for (std::size_t k = 0; k + 5 <= n; k += 5) file[u32(p + k) % len] = p[k + 4];
  }
  const hid_t f = open_image(file);
  if (f < 0) return 0;  // not an HDF5 file: read_checkpoint refuses it at its open
  try {
    const Checkpoint c = read_checkpoint(f, "checkpoint.h5", *w.model);
    for (double x : c.xc)
      if (!std::isfinite(x)) broken("accepted a checkpoint whose unknowns are not finite");
    for (double x : c.xp)
      if (!std::isfinite(x)) broken("accepted a checkpoint whose previous unknowns are not finite");
  } catch (const InputError&) {
  } catch (const std::bad_alloc&) {
    broken("std::bad_alloc: a size read from the file was trusted");
  } catch (const std::runtime_error&) {
  } catch (const std::exception& e) {
    broken(std::string("unexpected exception: ") + e.what());
  }
  // Accepted or refused, the reader must leave nothing of the file open (an
  // object left open keeps the file and its memory after H5Fclose).
  if (H5Fget_obj_count(f, H5F_OBJ_DATASET | H5F_OBJ_GROUP | H5F_OBJ_DATATYPE | H5F_OBJ_ATTR) != 0)
    broken("the reader left an HDF5 object open");
  H5Fclose(f);
  if (H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) != 0) broken("an HDF5 file stayed open after H5Fclose");
  return 0;
}
