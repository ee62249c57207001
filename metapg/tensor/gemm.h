#pragma once

// The engine's one matrix product, on oneDNN's dnnl_sgemm (single-threaded by design: a
// training run owns one core, parallelism comes from running seeds side by side).

#include <vector>

namespace metapg {

// Row-major C = alpha * op(A) * op(B) + beta * C, with op(A) [m, k], op(B) [k, n], C [m, n].
// lda/ldb/ldc are the row strides of A, B and C as stored (A is [k, m] when transposed).
// beta == 0 overwrites C (NaN in C does not propagate). Throws InternalError on a oneDNN error.
void Gemm(bool transpose_a, bool transpose_b, int m, int n, int k, float alpha, const float* a,
          int lda, const float* b, int ldb, float beta, float* c, int ldc);

// Gemm with beta 0 and alpha 1, then c[i][j] += bias[j], then (with relu) c = c > 0 ? c : 0
// (NaN gives 0). Where the product runs on the thread's matrix engine, the bias and the ReLU are
// the kernel's epilogue, with the same bits as the separate pass (a float add, then max with 0);
// elsewhere GemmWithBias does the product only and returns false: the caller applies the
// bias (and ReLU) in its own pass, so that f32 stays as it was.
bool GemmWithBias(int m, int n, int k, const float* a, int lda, const float* b, int ldb,
                  const float* bias, bool relu, float* c, int ldc);

// While one lives, GemmWithBias on the calling thread leaves the bias and ReLU to the caller's
// pass everywhere (benchmarks measure the epilogue against it). Scopes nest.
class ScopedSeparateBiasPass {
 public:
  ScopedSeparateBiasPass();
  ~ScopedSeparateBiasPass();
  ScopedSeparateBiasPass(const ScopedSeparateBiasPass&) = delete;
  ScopedSeparateBiasPass& operator=(const ScopedSeparateBiasPass&) = delete;
};

// One call of Gemm, as recorded by GemmRecorder.
struct GemmCall {
  bool transpose_a = false, transpose_b = false;
  int m = 0, n = 0, k = 0, lda = 0, ldb = 0, ldc = 0;
  float beta = 0.0f;
};

// Records the shapes of the Gemm calls the calling thread makes while it is alive (benchmarks
// replay them to measure what the products alone cost; not for the hot loop, it allocates).
// Recorders do not nest.
class GemmRecorder {
 public:
  GemmRecorder();
  ~GemmRecorder();
  GemmRecorder(const GemmRecorder&) = delete;
  GemmRecorder& operator=(const GemmRecorder&) = delete;

  const std::vector<GemmCall>& calls() const { return calls_; }

 private:
  std::vector<GemmCall> calls_;
};

// Makes oneDNN's OpenMP runtime use one thread for products issued from the calling thread
// (omp_set_num_threads is per thread). Each training thread calls this once.
void UseOneThreadInThisThread();

}  // namespace metapg
