#include "metapg/tensor/product_engine.h"

#include <dnnl.h>
#include <omp.h>

#include <algorithm>

#include "metapg/core/check.h"

namespace metapg {
namespace {

thread_local ProductEngine* current_engine = nullptr;

#define METAPG_DNNL(call)                                                                 \
  do {                                                                                    \
    const dnnl_status_t status_ = (call);                                                 \
    METAPG_CHECK(status_ == dnnl_success) << #call << ": oneDNN status " << int(status_); \
  } while (0)

}  // namespace

struct ProductEngine::Handles {
  dnnl_engine_t engine = nullptr;
  dnnl_stream_t stream = nullptr;
};

// One shape's primitive and its memory objects (handles set per call).
struct ProductEngine::Entry {
  bool transpose_a = false, transpose_b = false, accumulate = false;
  int m = 0, n = 0, k = 0, ldc = 0;
  Epilogue epilogue = Epilogue::kNone;
  dnnl_primitive_t primitive = nullptr;
  dnnl_memory_t src = nullptr, weights = nullptr, dst = nullptr, bias = nullptr,
                scratchpad = nullptr;
  std::vector<unsigned char> scratchpad_buffer;
  dnnl_exec_arg_t args[5] = {};
  int arg_count = 0;

  ~Entry() {
    for (dnnl_memory_t mem : {src, weights, dst, bias, scratchpad}) {
      if (mem != nullptr) dnnl_memory_destroy(mem);
    }
    if (primitive != nullptr) dnnl_primitive_destroy(primitive);
  }
};

// A constant second operand's bf16 copy, in its stored orientation and K-stacked like
// StackOperand's. Plain, not the kernel's blocked layout: the kernel re-blocks plain bf16
// weights cheaply as it reads them, while oneDNN's f32 -> blocked bf16 reorder took a quarter
// of a bf16 update in a profile (jit_uni_reorder_kernel_f32, Cartpole sizes), more than the
// products it fed.
struct ProductEngine::WeightCopy {
  const float* source = nullptr;
  int rows = 0, cols = 0, ld = 0;
  bool k_along_rows = false;
  std::vector<Bf16> buffer;
  int64_t step = -1;
};

ProductEngine::ProductEngine(Precision precision)
    : precision_(precision),
      passes_(precision == Precision::kBf16x3 ? 3 : 1),
      handles_(std::make_unique<Handles>()) {
  if (precision_ == Precision::kF32) return;
  RequirePrecisionSupported(precision_);
  METAPG_DNNL(dnnl_engine_create(&handles_->engine, dnnl_cpu, 0));
  METAPG_DNNL(dnnl_stream_create(&handles_->stream, handles_->engine, dnnl_stream_default_flags));
}

ProductEngine::~ProductEngine() {
  weight_copies_.clear();
  entries_.clear();
  if (handles_->stream != nullptr) dnnl_stream_destroy(handles_->stream);
  if (handles_->engine != nullptr) dnnl_engine_destroy(handles_->engine);
}

bool ProductEngine::UsesMatrixEngine(int m, int n, int k, float alpha) const {
  return precision_ != Precision::kF32 && alpha == 1.0f && std::min({m, n, k}) >= kMinDim;
}

bool ProductEngine::fixed_shapes() const { return precision_ != Precision::kF32; }

void ProductEngine::AddConstantRange(const float* begin, size_t count, const Bf16* copy) {
  METAPG_CHECK(copy == nullptr || passes_ == 1)
      << "bf16 copies of constant ranges serve one-pass bf16 products only";
  constant_ranges_.push_back({begin, begin + count, copy});
}

const ProductEngine::ConstantRange* ProductEngine::FindConstantRange(const float* p) const {
  for (const ConstantRange& range : constant_ranges_) {
    if (p >= range.begin && p < range.end) return &range;
  }
  return nullptr;
}

ProductEngine::Entry& ProductEngine::FindOrCreate(bool transpose_a, bool transpose_b, int m, int n,
                                                  int k, bool accumulate, int ldc,
                                                  Epilogue epilogue) {
  for (const std::unique_ptr<Entry>& e : entries_) {
    if (e->m == m && e->n == n && e->k == k && e->ldc == ldc && e->accumulate == accumulate &&
        e->transpose_a == transpose_a && e->transpose_b == transpose_b && e->epilogue == epilogue) {
      return *e;
    }
  }
  // a primitive fixes its thread count when it is made: make it for one thread whatever the
  // caller's OpenMP setting (a training run owns one core).
  const int saved_threads = omp_get_max_threads();
  omp_set_num_threads(1);
  struct RestoreThreads {
    int n;
    ~RestoreThreads() { omp_set_num_threads(n); }
  } restore{saved_threads};
  auto e = std::make_unique<Entry>();
  e->transpose_a = transpose_a;
  e->transpose_b = transpose_b;
  e->accumulate = accumulate;
  e->m = m;
  e->n = n;
  e->k = k;
  e->ldc = ldc;
  e->epilogue = epilogue;
  const dnnl_dim_t depth = static_cast<dnnl_dim_t>(passes_) * k;  // K, stacked for bf16x3

  // The bf16 copies are contiguous in the orientation the operands are stored in; a
  // transposed operand is the same buffer read with swapped strides.
  const dnnl_dims_t src_dims = {m, depth};
  const dnnl_dims_t src_strides = {transpose_a ? 1 : depth, transpose_a ? m : 1};
  const dnnl_dims_t weights_dims = {depth, n};
  const dnnl_dims_t weights_strides = {transpose_b ? 1 : n, transpose_b ? depth : 1};
  const dnnl_dims_t dst_dims = {m, n};
  const dnnl_dims_t dst_strides = {ldc, 1};
  const dnnl_dims_t bias_dims = {1, n};
  const dnnl_dims_t bias_strides = {n, 1};
  dnnl_memory_desc_t src_md, weights_md, dst_md, bias_md;
  METAPG_DNNL(dnnl_memory_desc_init_by_strides(&src_md, 2, src_dims, dnnl_bf16, src_strides));
  METAPG_DNNL(
      dnnl_memory_desc_init_by_strides(&weights_md, 2, weights_dims, dnnl_bf16, weights_strides));
  METAPG_DNNL(dnnl_memory_desc_init_by_strides(&dst_md, 2, dst_dims, dnnl_f32, dst_strides));
  METAPG_DNNL(dnnl_memory_desc_init_by_strides(&bias_md, 2, bias_dims, dnnl_f32, bias_strides));
  const bool has_bias = epilogue != Epilogue::kNone;
  dnnl_matmul_desc_t desc;
  METAPG_DNNL(
      dnnl_matmul_desc_init(&desc, &src_md, &weights_md, has_bias ? &bias_md : nullptr, &dst_md));

  dnnl_primitive_attr_t attr = nullptr;
  METAPG_DNNL(dnnl_primitive_attr_create(&attr));
  METAPG_DNNL(dnnl_primitive_attr_set_scratchpad_mode(attr, dnnl_scratchpad_mode_user));
  dnnl_post_ops_t post_ops = nullptr;
  if (accumulate || epilogue == Epilogue::kBiasRelu) {
    METAPG_DNNL(dnnl_post_ops_create(&post_ops));
    if (accumulate) METAPG_DNNL(dnnl_post_ops_append_sum(post_ops, 1.0f));
    // ReLU with a zero slope: oneDNN takes max(x, 0) with 0 winning over NaN and -0, as
    // MlpForward's pass does (ProductEngineScopeTest.TheBiasAndReluEpilogueIsTheSeparatePass).
    if (epilogue == Epilogue::kBiasRelu) {
      METAPG_DNNL(dnnl_post_ops_append_eltwise(post_ops, 1.0f, dnnl_eltwise_relu, 0.0f, 0.0f));
    }
    METAPG_DNNL(dnnl_primitive_attr_set_post_ops(attr, post_ops));
  }
  dnnl_primitive_desc_t pd = nullptr;
  const dnnl_status_t created =
      dnnl_primitive_desc_create(&pd, &desc, attr, handles_->engine, nullptr);
  if (post_ops != nullptr) dnnl_post_ops_destroy(post_ops);
  dnnl_primitive_attr_destroy(attr);
  METAPG_CHECK(created == dnnl_success) << "no oneDNN bf16 matmul for m=" << m << " n=" << n
                                        << " k=" << k << " (status " << int(created) << ")";
  const dnnl_memory_desc_t* scratch_md =
      dnnl_primitive_desc_query_md(pd, dnnl_query_scratchpad_md, 0);
  const size_t scratch_bytes = scratch_md == nullptr ? 0 : dnnl_memory_desc_get_size(scratch_md);
  const dnnl_status_t made = dnnl_primitive_create(&e->primitive, pd);
  if (made == dnnl_success) {
    METAPG_DNNL(dnnl_memory_create(&e->src, &src_md, handles_->engine, DNNL_MEMORY_NONE));
    METAPG_DNNL(dnnl_memory_create(&e->weights, &weights_md, handles_->engine, DNNL_MEMORY_NONE));
    METAPG_DNNL(dnnl_memory_create(&e->dst, &dst_md, handles_->engine, DNNL_MEMORY_NONE));
    e->args[0] = {DNNL_ARG_SRC, e->src};
    e->args[1] = {DNNL_ARG_WEIGHTS, e->weights};
    e->args[2] = {DNNL_ARG_DST, e->dst};
    e->arg_count = 3;
    if (has_bias) {
      METAPG_DNNL(dnnl_memory_create(&e->bias, &bias_md, handles_->engine, DNNL_MEMORY_NONE));
      e->args[e->arg_count++] = {DNNL_ARG_BIAS, e->bias};
    }
    if (scratch_bytes > 0) {
      e->scratchpad_buffer.resize(scratch_bytes);
      METAPG_DNNL(dnnl_memory_create(&e->scratchpad, scratch_md, handles_->engine,
                                     e->scratchpad_buffer.data()));
      e->args[e->arg_count++] = {DNNL_ARG_SCRATCHPAD, e->scratchpad};
    }
  }
  dnnl_primitive_desc_destroy(pd);
  METAPG_CHECK(made == dnnl_success) << "oneDNN could not make a bf16 matmul primitive";

  const size_t a_size = static_cast<size_t>(m) * depth, b_size = static_cast<size_t>(depth) * n;
  if (a_bf16_.size() < a_size) a_bf16_.resize(a_size);
  if (b_bf16_.size() < b_size) b_bf16_.resize(b_size);
  entries_.push_back(std::move(e));
  return *entries_.back();
}

namespace {

// Rounds the stored rows×cols operand into buffer, contiguous, K-stacked for bf16x3: the
// parts go side by side along K, which is the stored rows when k_along_rows and the columns
// otherwise. The first operand stacks (hi, hi, lo), the second (lo_in_middle) (hi, lo, hi),
// so the depth-3K product is hi·hi + hi·lo + lo·hi.
void StackOperand(const float* src, int rows, int cols, int ld, bool k_along_rows, int passes,
                  bool lo_in_middle, Bf16* buffer) {
  if (passes == 1) {
    ToBf16Parts(src, rows, cols, ld, {buffer, nullptr, nullptr, cols});
    return;
  }
  const size_t block = k_along_rows ? static_cast<size_t>(rows) * cols : cols;
  const int dst_ld = k_along_rows ? cols : 3 * cols;
  Bf16* const blocks[3] = {buffer, buffer + block, buffer + 2 * block};
  Bf16Parts parts;
  parts.dst_ld = dst_ld;
  parts.hi = blocks[0];
  parts.lo = lo_in_middle ? blocks[1] : blocks[2];
  parts.hi_copy = lo_in_middle ? blocks[2] : blocks[1];
  ToBf16Parts(src, rows, cols, ld, parts);
}

}  // namespace

void ProductEngine::Multiply(bool transpose_a, bool transpose_b, int m, int n, int k,
                             const float* a, int lda, const float* b, int ldb, float beta, float* c,
                             int ldc, Epilogue epilogue, const float* bias) {
  METAPG_CHECK(beta == 0.0f || beta == 1.0f)
      << "matrix-engine products take beta 0 or 1, got " << beta;
  METAPG_CHECK(epilogue == Epilogue::kNone || (beta == 0.0f && bias != nullptr))
      << "a bias epilogue needs beta 0 and a bias";
  const ConstantRange* constant_b = FindConstantRange(b);
  Entry& e = FindOrCreate(transpose_a, transpose_b, m, n, k, beta == 1.0f, ldc, epilogue);
  // A is stored [k, m] when transposed, so its K runs along the stored rows; B is stored
  // [k, n] unless transposed.
  StackOperand(a, transpose_a ? k : m, transpose_a ? m : k, lda, /*k_along_rows=*/transpose_a,
               passes_, /*lo_in_middle=*/false, a_bf16_.data());
  const int b_rows = transpose_b ? n : k, b_cols = transpose_b ? k : n;
  Bf16* weights = nullptr;
  if (constant_b) {
    weights = ConstantWeights(*constant_b, b, b_rows, b_cols, ldb, /*k_along_rows=*/!transpose_b);
  } else {
    StackOperand(b, b_rows, b_cols, ldb, /*k_along_rows=*/!transpose_b, passes_,
                 /*lo_in_middle=*/true, b_bf16_.data());
    weights = b_bf16_.data();
  }
  METAPG_DNNL(dnnl_memory_set_data_handle(e.src, a_bf16_.data()));
  METAPG_DNNL(dnnl_memory_set_data_handle(e.weights, weights));
  METAPG_DNNL(dnnl_memory_set_data_handle(e.dst, c));
  if (e.bias != nullptr) METAPG_DNNL(dnnl_memory_set_data_handle(e.bias, const_cast<float*>(bias)));
  METAPG_DNNL(dnnl_primitive_execute(e.primitive, handles_->stream, e.arg_count, e.args));
  ++products_;
  if (epilogue != Epilogue::kNone) ++bias_products_;
  METAPG_DNNL(dnnl_stream_wait(handles_->stream));
}

Bf16* ProductEngine::ConstantWeights(const ConstantRange& range, const float* b, int rows, int cols,
                                     int ld, bool k_along_rows) {
  if (range.copy != nullptr && ld == cols && b + static_cast<size_t>(rows) * cols <= range.end) {
    // the owner's copy holds exactly what StackOperand would write: the rows×cols block
    // is dense in both. oneDNN only reads weights, hence the cast.
    ++copy_reads_;
    return const_cast<Bf16*>(range.copy + (b - range.begin));
  }
  WeightCopy* copy = nullptr;
  for (const std::unique_ptr<WeightCopy>& c : weight_copies_) {
    // bf16 copies do not depend on the orientation; bf16x3's K-stacking does.
    if (c->source == b && c->rows == rows && c->cols == cols && c->ld == ld &&
        (passes_ == 1 || c->k_along_rows == k_along_rows)) {
      copy = c.get();
      break;
    }
  }
  if (copy == nullptr) {
    auto c = std::make_unique<WeightCopy>();
    *c = {b, rows, cols, ld, k_along_rows, {}, -1};
    c->buffer.resize(static_cast<size_t>(passes_) * rows * cols);
    weight_copies_.push_back(std::move(c));
    copy = weight_copies_.back().get();
  }
  if (copy->step != step_) {
    StackOperand(b, rows, cols, ld, k_along_rows, passes_, /*lo_in_middle=*/true,
                 copy->buffer.data());
    copy->step = step_;
    ++constant_conversions_;
  }
  return copy->buffer.data();
}

ScopedProductEngine::ScopedProductEngine(ProductEngine* engine) : saved_(current_engine) {
  current_engine = engine;
  if (engine != nullptr) engine->BeginStep();
}

ScopedProductEngine::~ScopedProductEngine() { current_engine = saved_; }

ProductEngine* CurrentProductEngine() { return current_engine; }

bool ProductShapesFixed() { return current_engine != nullptr && current_engine->fixed_shapes(); }

bool ReducedPrecisionInstalled() {
  return current_engine != nullptr && current_engine->precision() != Precision::kF32;
}

}  // namespace metapg
