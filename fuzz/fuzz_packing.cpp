// libFuzzer target over the packing reader (parse_packing). Besides crashes and
// sanitizer reports it checks: every error is an InputError naming the file,
// and a packing that is accepted is valid (particles inside the cell, radii
// positive and finite, at least one particle).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "packing/packing_io.hpp"

namespace {

[[noreturn]] void broken(const std::string& why) {
  std::fprintf(stderr, "fuzz_packing: %s\n", why.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace linkfem;
  // The first byte chooses whether the deck also gives a cell (as a Cell record would).
  std::optional<Eigen::Vector3d> cell;
  if (size > 0 && (data[0] & 1)) cell = Eigen::Vector3d(4, 4, 4);
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Packing p = parse_packing(text, "fuzz.txt", cell);
    if (p.size() == 0 || p.r.size() != p.size()) broken("accepted a packing without particles");
    if (!(p.cell.minCoeff() > 0) || !p.cell.allFinite()) broken("accepted a bad cell");
    for (size_t i = 0; i < p.size(); ++i) {
      if (!(p.r[i] > 0) || !std::isfinite(p.r[i])) broken("accepted a bad radius");
      for (int k = 0; k < 3; ++k)
        if (!(p.x[i][k] >= 0 && p.x[i][k] < p.cell[k])) broken("accepted a particle outside the cell");
    }
  } catch (const InputError& e) {
    if (e.loc().file != "fuzz.txt") broken("error without the file name: " + std::string(e.what()));
    if (e.message().empty()) broken("error without a message");
  }
  return 0;
}
