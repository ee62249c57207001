#pragma once

// Runs Gemm's products in a reduced precision on the CPU's matrix engine (AMX), for the
// thread that installs it with ScopedProductEngine. Callers of Gemm do not change: with no
// engine installed (or an f32 one) every product is dnnl_sgemm, bit for bit as before.
//
// Which products move (UsesMatrixEngine): all but the thinnest. Products with a dimension
// below kMinDim stay in float32, on ThinProduct's kernels (thin_product.h), which are faster
// there than the bf16 matmul or dnnl_sgemm. A moved product rounds its
// two operands to bf16 (or splits them into bf16 high and low parts for bf16x3, stacked along K so
// that the three passes are one product of depth 3K), multiplies on oneDNN's matmul primitive,
// accumulates and writes f32.
//
// Operands that stay fixed through a step (the networks' weights during one update; see
// AddConstantRange) are converted once per step and reused by every product of the step
// that reads them: a weight matrix is read by several products an update (forward at s_t and
// s_t+1, backward through it). In bf16 their owner can keep the bf16 copy itself (the agent's
// Adam writes it as it updates the weights), and then nothing is converted.
//
// oneDNN's AMX matmul takes no run-time dimensions, so each shape has its own primitive,
// created the first time the engine meets that shape and kept for the engine's life (a
// Learner runs its losses once on zeros when it is built, so its updates create none). The
// operands' bf16 copies live in buffers the engine owns, grown only when a primitive is made.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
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

  // Whether callers that could choose a product's M at run time (MlpBackward's packing of
  // live rows) should keep it fixed, so that a learner meets every shape, hence makes every
  // primitive, in its first update: true on the matrix engine. (Measured at Cartpole and
  // Walker sizes: packing padded to 16- or 32-row buckets was within noise of not packing,
  // and made new primitives hundreds of updates in.)
  bool fixed_shapes() const;

  // Primitives made so far (tests: none after the first update).
  int primitive_count() const { return static_cast<int>(entries_.size()); }

  // Declares [begin, begin + count) as memory that no product of a step writes and that
  // changes only between steps (a network's parameters). Second operands (B) read from there
  // are converted once per step. Ranges stay declared for the engine's life.
  //
  // With `copy` (bf16 precision only), the range's owner keeps copy [count] equal to the
  // range rounded to bf16 (ToBf16Parts) at every step's start, as the agent's optimizer does
  // in the pass that writes the parameters: operands stored densely there (ld equal to their
  // width) are then read from the copy and not converted at all.
  void AddConstantRange(const float* begin, size_t count, const Bf16* copy = nullptr);
  // Starts a step: memory in the constant ranges may have changed since the last one.
  // ScopedProductEngine calls it.
  void BeginStep() { ++step_; }
  // Conversions of constant operands made so far (tests: one per operand and step).
  int64_t constant_conversions() const { return constant_conversions_; }
  // Products that read their second operand from a range's bf16 copy (tests).
  int64_t copy_reads() const { return copy_reads_; }
  // Products run so far, and how many of them had a bias epilogue.
  int64_t products() const { return products_; }
  int64_t bias_products() const { return bias_products_; }

  // What a product adds to its result in the kernel's epilogue (GemmWithBias): nothing, a
  // bias per column, or the bias and then a ReLU (max with 0, NaN giving 0).
  enum class Epilogue { kNone, kBias, kBiasRelu };

  // Gemm's contract (row-major, beta 0 or 1); only for shapes UsesMatrixEngine accepts. With
  // an epilogue other than kNone, beta is 0 and bias holds n floats.
  void Multiply(bool transpose_a, bool transpose_b, int m, int n, int k, const float* a, int lda,
                const float* b, int ldb, float beta, float* c, int ldc,
                Epilogue epilogue = Epilogue::kNone, const float* bias = nullptr);

  // Products with m, n and k all at least this go to the matrix engine. Below it (a layer of
  // 1 to 6 inputs or outputs, 5 or 6 rows of a weight gradient) the bf16 matmul is no faster
  // than dnnl_sgemm, and ThinProduct's float kernels beat both; Walker's 24- and 30-wide layers run
  // ~2x faster on AMX, its 12-wide policy outputs about the same either way (update_bench's shape
  // table, docs/PERFORMANCE.md).
  static constexpr int kMinDim = 8;

 private:
  struct Entry;
  struct WeightCopy;
  Entry& FindOrCreate(bool transpose_a, bool transpose_b, int m, int n, int k, bool accumulate,
                      int ldc, Epilogue epilogue);
  struct ConstantRange {
    const float* begin;
    const float* end;
    const Bf16* copy;  // null: converted once per step
  };
  // The declared range holding p, or null.
  const ConstantRange* FindConstantRange(const float* p) const;
  // The bf16 copy of the stored rows×cols operand b, converted at most once per step.
  Bf16* ConstantWeights(const ConstantRange& range, const float* b, int rows, int cols, int ld,
                        bool k_along_rows);

  Precision precision_;
  int passes_;  // 1 (bf16) or 3 (bf16x3)
  struct Handles;
  std::unique_ptr<Handles> handles_;
  std::vector<std::unique_ptr<Entry>> entries_;
  std::vector<std::unique_ptr<WeightCopy>> weight_copies_;
  std::vector<ConstantRange> constant_ranges_;
  int64_t step_ = 0;
  int64_t constant_conversions_ = 0;
  int64_t copy_reads_ = 0;
  int64_t products_ = 0;
  int64_t bias_products_ = 0;
  std::vector<Bf16> a_bf16_, b_bf16_;
};

// Installs an engine for the calling thread's Gemm calls while it lives (nullptr or an f32
// engine: dnnl_sgemm), starting a step of it (BeginStep). Scopes nest; the innermost wins.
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

// fixed_shapes() of the calling thread's engine; false with none installed.
bool ProductShapesFixed();

// Whether the calling thread's products run in a reduced precision (an engine other than f32
// is installed): the tanh-Gaussian head then takes its vector forms (nn/tanh_gaussian_vector.h).
bool ReducedPrecisionInstalled();

}  // namespace metapg
