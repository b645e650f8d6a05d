// STREAM-like triad on T threads: the machine's sustainable memory bandwidth,
// the bound that assembly and SpMV are compared with (src/util/triad.hpp; a
// homogenization measures it in its own run with -linkfem_hardware_bound).
// Usage: linkfem_stream [threads] [million elements]
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "util/triad.hpp"

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : int(std::thread::hardware_concurrency());
  const std::size_t n = std::size_t((argc > 2 ? std::atof(argv[2]) : 40.0) * 1e6);
  std::printf("{\"threads\": %d, \"elements\": %zu, \"triad_GBps\": %.3f}\n", threads, n,
              linkfem::triad_bandwidth(n, threads));
  return 0;
}
