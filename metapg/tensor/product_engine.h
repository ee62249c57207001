#pragma once

// Runs Gemm's products in a reduced precision on the CPU's matrix engine (AMX), for the
// thread that installs it with ScopedProductEngine. Callers of Gemm do not change: with no
// engine installed (or an f32 one) every product is dnnl_sgemm, bit for bit as before.
//
// Which products move (UsesMatrixEngine): the wide ones. The thin input and output layers
// (K or N below kMinWideDim) stay on dnnl_sgemm, where they are as fast or faster (measured:
// docs/PERFORMANCE.md). A moved product rounds its two operands to bf16 (or splits them into
// bf16 high and low parts for bf16x3, stacked along K so that the three passes are one
// product of depth 3K), multiplies on oneDNN's matmul primitive, accumulates and writes f32.
//
// oneDNN's AMX matmul takes no run-time dimensions, so each shape has its own primitive,
// created the first time the engine meets that shape and kept for the engine's life (a
// learner meets all of its shapes in its first update; later updates create none). The
// operands' bf16 copies live in buffers the engine owns, grown only when a primitive is made.

#include <cstdint>
#include <memory>
#include <vector>

#include "metapg/tensor/bf16.h"
#include "metapg/tensor/gemm.h"
#include "metapg/tensor/precision.h"

namespace metapg {

class ProductEngine {
 public:
  // Throws InputError when this process cannot run `precision` (PrecisionUnsupportedReason).
  explicit ProductEngine(Precision precision);
  ~ProductEngine();
  ProductEngine(const ProductEngine&) = delete;
  ProductEngine& operator=(const ProductEngine&) = delete;

  Precision precision() const { return precision_; }

  // Whether Gemm sends a product of this shape here rather than to dnnl_sgemm.
  bool UsesMatrixEngine(int m, int n, int k, float alpha) const;

  // Rows of a product's M that a caller who chooses M at run time (MlpBackward's packing of
  // live rows) should round up to, so that few shapes, hence few primitives, arise: 1 for f32.
  int row_quantum() const;

  // Primitives made so far (tests: none after the first update).
  int primitive_count() const { return static_cast<int>(entries_.size()); }

  // Gemm's contract (row-major, beta 0 or 1); only for shapes UsesMatrixEngine accepts.
  void Multiply(bool transpose_a, bool transpose_b, int m, int n, int k, const float* a, int lda,
                const float* b, int ldb, float beta, float* c, int ldc);

  static constexpr int kMinWideDim = 32;

 private:
  struct Entry;
  Entry& FindOrCreate(bool transpose_a, bool transpose_b, int m, int n, int k, bool accumulate,
                      int ldc);

  Precision precision_;
  int passes_;  // 1 (bf16) or 3 (bf16x3)
  struct Handles;
  std::unique_ptr<Handles> handles_;
  std::vector<std::unique_ptr<Entry>> entries_;
  std::vector<Bf16> a_bf16_, b_bf16_;
};

// Installs an engine for the calling thread's Gemm calls while it lives (nullptr or an f32
// engine: dnnl_sgemm). Scopes nest; the innermost wins.
class ScopedProductEngine {
 public:
  explicit ScopedProductEngine(ProductEngine* engine);
  ~ScopedProductEngine();
  ScopedProductEngine(const ScopedProductEngine&) = delete;
  ScopedProductEngine& operator=(const ScopedProductEngine&) = delete;

 private:
  ProductEngine* saved_;
};

// The calling thread's installed engine, or nullptr.
ProductEngine* CurrentProductEngine();

// Rows that a run-time M should be rounded up to on this thread (1 unless an engine is on).
int ProductRowQuantum();

}  // namespace metapg
