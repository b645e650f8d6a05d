#pragma once
/// Deterministic parallel loops for the packing generator: work is cut into
/// fixed blocks of particles independent of the number of threads, and every
/// sum is taken per block and then added in block order. So results are the
/// same bit for bit with 1 or many threads.
#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace linkfem {

/// Particles per block: large enough that a block's work dwarfs the loop
/// overhead, small enough to balance two to a few dozen threads.
inline constexpr std::size_t kPackingBlock = 4096;

/// Number of blocks that cover n items.
inline std::size_t block_count(std::size_t n) { return (n + kPackingBlock - 1) / kPackingBlock; }

/// Call fn(b) for every block b in [0, nblocks), split statically over
/// `threads` std::threads (the caller's thread does the first share). Threads
/// are started per call: the generator only asks for more than one when a
/// call costs milliseconds, so starting them (tens of µs) does not matter.
template <class Fn>
void parallel_blocks(std::size_t nblocks, int threads, Fn&& fn) {
  const std::size_t t = std::max<std::size_t>(1, std::min<std::size_t>(threads, nblocks));
  if (t == 1) {
    for (std::size_t b = 0; b < nblocks; ++b) fn(b);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(t - 1);
  auto run = [&](std::size_t k) {
    const std::size_t lo = nblocks * k / t, hi = nblocks * (k + 1) / t;
    for (std::size_t b = lo; b < hi; ++b) fn(b);
  };
  for (std::size_t k = 1; k < t; ++k) pool.emplace_back(run, k);
  run(0);
  for (auto& th : pool) th.join();
}

}  // namespace linkfem
