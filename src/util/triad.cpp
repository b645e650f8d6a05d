#include "util/triad.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

namespace linkfem {

double triad_bandwidth(std::size_t n, int threads, int repeats) {
  threads = std::max(threads, 1);
  std::unique_ptr<double[]> a(new double[n]), b(new double[n]), c(new double[n]);
  auto parallel = [&](auto&& body) {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] { body(n * std::size_t(t) / threads, n * std::size_t(t + 1) / threads); });
    for (auto& th : pool) th.join();
  };
  // First touch by the thread that uses each page.
  parallel([&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) a[i] = 0, b[i] = 1, c[i] = 2;
  });
  double best = 1e300;
  for (int rep = 0; rep < repeats; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    parallel([&](std::size_t lo, std::size_t hi) {
      const double s = 3.0;
      for (std::size_t i = lo; i < hi; ++i) a[i] = b[i] + s * c[i];
    });
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  // Read back, so that the compiler cannot drop the passes.
  volatile double sink = a[n / 2];
  (void)sink;
  return 3.0 * sizeof(double) * double(n) / best / 1e9;
}

}  // namespace linkfem
