#pragma once

// f32 kernels for thin matrix products: those with m, n or k below ProductEngine::kMinDim (a
// network's 1- to 7-wide input or output layer, its weight gradients), which a reduced-precision
// engine leaves in float32. dnnl_sgemm is slow on these skinny shapes (a 64x2x256 product takes
// ~3 µs for 32K FMAs); these keep the small dimension in registers instead.
//
// Gemm sends a product here only while a reduced-precision engine is installed on the thread
// (the product does not go to the engine): the kernels sum in another order than dnnl_sgemm, so
// float32 updates, with no engine, stay dnnl_sgemm bit for bit.

namespace metapg {

// Whether ThinProduct computes this product on this CPU (AVX-512F; beta 0 or 1; a dimension
// below kThinMaxDim; a transposed B only where k is thin).
bool ThinProductCovers(bool transpose_a, bool transpose_b, int m, int n, int k, float beta);

// Gemm's contract (row-major C = alpha * op(A) * op(B) + beta * C, m, n, k > 0, beta == 0
// overwrites C) for the products ThinProductCovers accepts: returns false, touching nothing,
// for the others. Sums in float32, with fused multiply-adds. Allocates only the first time a
// thread meets a larger transposed operand to repack (a thread-local buffer).
bool ThinProduct(bool transpose_a, bool transpose_b, int m, int n, int k, float alpha,
                 const float* a, int lda, const float* b, int ldb, float beta, float* c, int ldc);

// Benchmarks: while one lives, ThinProduct declines every product on the calling thread, so
// that Gemm runs the thin products on dnnl_sgemm as it did before these kernels (update_bench
// interleaves updates with and without them). Scopes nest.
class ScopedThinProductsOff {
 public:
  ScopedThinProductsOff();
  ~ScopedThinProductsOff();
  ScopedThinProductsOff(const ScopedThinProductsOff&) = delete;
  ScopedThinProductsOff& operator=(const ScopedThinProductsOff&) = delete;

 private:
  bool saved_;
};

// A product is thin when one of m, n, k is below this: the kernels hold up to 7 rows, columns
// or depth steps in registers. (ProductEngine::kMinDim's value today; Gemm asks the engine
// first, so shapes it takes never come here.)
inline constexpr int kThinMaxDim = 8;

}  // namespace metapg
