#pragma once

// Shared by the benchmark programs: the single-thread sgemm peak that engine figures are
// reported against, measured in the same process as the figures themselves.

#include <algorithm>
#include <chrono>
#include <vector>

#include "metapg/tensor/gemm.h"

namespace metapg::bench {

// Best-of-`repeats` GFLOP/s of one row-major n x n x n product on the calling thread (call
// UseOneThreadInThisThread first for the single-thread peak). n = 1024 takes ~13 ms a product
// on one AVX-512 core.
inline double MeasureSgemmPeakGflops(int n = 1024, int repeats = 10) {
  std::vector<float> a(static_cast<size_t>(n) * n, 0.5f), b(a.size(), 0.25f), c(a.size());
  // warm up: oneDNN's kernel generation and the core's clock ramp.
  for (int r = 0; r < 4; ++r) {
    Gemm(false, false, n, n, n, 1.0f, a.data(), n, b.data(), n, 0.0f, c.data(), n);
  }
  double best_seconds = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    Gemm(false, false, n, n, n, 1.0f, a.data(), n, b.data(), n, 0.0f, c.data(), n);
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    best_seconds = std::min(best_seconds, elapsed.count());
  }
  return 2.0 * n * n * n / best_seconds * 1e-9;
}

}  // namespace metapg::bench
