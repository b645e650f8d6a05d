#pragma once
/// The machine's sustainable memory bandwidth, measured: a STREAM-like triad
/// a[i] = b[i] + s·c[i], the bound that assembly and SpMV are compared with
/// (bench/RESULTS.md, "Hardware bound").
#include <cstddef>

namespace linkfem {

/// Best of `repeats` triad passes over three arrays of n doubles, split over
/// `threads` threads (each first-touches its part), in GB/s: 3·8·n bytes per pass.
double triad_bandwidth(std::size_t n, int threads = 1, int repeats = 10);

}  // namespace linkfem
