// STREAM-like triad a[i] = b[i] + s·c[i] on T threads: the machine's sustainable
// memory bandwidth, the bound that assembly and SpMV are compared with.
// Usage: linkfem_stream [threads] [million elements]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : int(std::thread::hardware_concurrency());
  const size_t n = (argc > 2 ? std::atof(argv[2]) : 40.0) * 1e6;
  std::unique_ptr<double[]> a(new double[n]), b(new double[n]), c(new double[n]);
  auto parallel = [&](auto&& body) {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] { body(n * t / threads, n * (t + 1) / threads); });
    for (auto& th : pool) th.join();
  };
  // First touch by the thread that uses each page.
  parallel([&](size_t lo, size_t hi) {
    for (size_t i = lo; i < hi; ++i) { a[i] = 0; b[i] = 1; c[i] = 2; }
  });
  double best = 1e300;
  for (int rep = 0; rep < 10; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    parallel([&](size_t lo, size_t hi) {
      const double s = 3.0;
      for (size_t i = lo; i < hi; ++i) a[i] = b[i] + s * c[i];
    });
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, dt);
  }
  const double gbs = 3.0 * sizeof(double) * double(n) / best / 1e9;
  std::printf("{\"threads\": %d, \"elements\": %zu, \"triad_GBps\": %.3f, \"check\": %.1f}\n", threads, n, gbs,
              a[n / 2]);
  return 0;
}
