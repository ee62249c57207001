#include "metapg/tensor/gemm.h"

#include <dnnl.h>
#include <omp.h>

#include "metapg/core/check.h"
#include "metapg/tensor/product_engine.h"
#include "metapg/tensor/thin_product.h"

namespace metapg {
namespace {

thread_local std::vector<GemmCall>* recording = nullptr;
thread_local int separate_bias_scopes = 0;

}  // namespace

GemmRecorder::GemmRecorder() {
  METAPG_CHECK(recording == nullptr) << "GemmRecorders do not nest";
  recording = &calls_;
}

GemmRecorder::~GemmRecorder() { recording = nullptr; }

void Gemm(bool transpose_a, bool transpose_b, int m, int n, int k, float alpha, const float* a,
          int lda, const float* b, int ldb, float beta, float* c, int ldc) {
  METAPG_CHECK(m >= 0 && n >= 0 && k >= 0) << "m=" << m << " n=" << n << " k=" << k;
  if (recording != nullptr) {
    recording->push_back({transpose_a, transpose_b, m, n, k, lda, ldb, ldc, beta});
  }
  if (m == 0 || n == 0) return;
  if (k == 0) {
    // oneDNN rejects some degenerate shapes; the product is empty, so only beta applies.
    for (int i = 0; i < m; ++i) {
      float* row = c + static_cast<size_t>(i) * ldc;
      for (int j = 0; j < n; ++j) row[j] = beta == 0.0f ? 0.0f : beta * row[j];
    }
    return;
  }
  if (ProductEngine* engine = CurrentProductEngine();
      engine != nullptr && engine->precision() != Precision::kF32) {
    if (engine->UsesMatrixEngine(m, n, k, alpha)) {
      engine->Multiply(transpose_a, transpose_b, m, n, k, a, lda, b, ldb, beta, c, ldc);
      return;
    }
    // the thin products a reduced-precision update leaves in float32. Only there: the kernels
    // sum in another order than dnnl_sgemm, and f32 updates stay dnnl_sgemm bit for bit.
    if (ThinProduct(transpose_a, transpose_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc)) return;
  }
  const dnnl_status_t status = dnnl_sgemm(transpose_a ? 'T' : 'N', transpose_b ? 'T' : 'N', m, n, k,
                                          alpha, a, lda, b, ldb, beta, c, ldc);
  METAPG_CHECK(status == dnnl_success)
      << "dnnl_sgemm status " << static_cast<int>(status) << " (m=" << m << " n=" << n << " k=" << k
      << " lda=" << lda << " ldb=" << ldb << " ldc=" << ldc << ")";
}

bool GemmWithBias(int m, int n, int k, const float* a, int lda, const float* b, int ldb,
                  const float* bias, bool relu, float* c, int ldc) {
  ProductEngine* engine = CurrentProductEngine();
  if (engine == nullptr || separate_bias_scopes > 0 || !engine->UsesMatrixEngine(m, n, k, 1.0f)) {
    Gemm(false, false, m, n, k, 1.0f, a, lda, b, ldb, 0.0f, c, ldc);
    return false;
  }
  if (recording != nullptr) recording->push_back({false, false, m, n, k, lda, ldb, ldc, 0.0f});
  engine->Multiply(false, false, m, n, k, a, lda, b, ldb, 0.0f, c, ldc,
                   relu ? ProductEngine::Epilogue::kBiasRelu : ProductEngine::Epilogue::kBias,
                   bias);
  return true;
}

ScopedSeparateBiasPass::ScopedSeparateBiasPass() { ++separate_bias_scopes; }
ScopedSeparateBiasPass::~ScopedSeparateBiasPass() { --separate_bias_scopes; }

void UseOneThreadInThisThread() { omp_set_num_threads(1); }

}  // namespace metapg
