#include "metapg/tensor/precision.h"

#include <dnnl.h>

#include <cstdlib>

#include "metapg/core/error.h"

namespace metapg {

Precision ParsePrecision(std::string_view name) {
  if (name == "f32") return Precision::kF32;
  if (name == "bf16x3") return Precision::kBf16x3;
  if (name == "bf16") return Precision::kBf16;
  throw InputError("unknown precision '" + std::string(name) + "'; known: f32, bf16x3, bf16");
}

std::string ToString(Precision precision) {
  switch (precision) {
    case Precision::kF32:
      return "f32";
    case Precision::kBf16x3:
      return "bf16x3";
    case Precision::kBf16:
      return "bf16";
  }
  return "?";
}

namespace {

// The kernel oneDNN picks for a small bf16 matmul: the one check that folds in the CPU,
// ONEDNN_MAX_CPU_ISA and the kernel's grant of AMX tile state (without which oneDNN silently
// falls back to non-AMX kernels).
std::string Bf16MatmulKernel() {
  dnnl_engine_t engine = nullptr;
  if (dnnl_engine_create(&engine, dnnl_cpu, 0) != dnnl_success) return "no oneDNN CPU engine";
  const dnnl_dims_t dims = {32, 32};
  dnnl_memory_desc_t a, b, c;
  dnnl_memory_desc_init_by_tag(&a, 2, dims, dnnl_bf16, dnnl_ab);
  dnnl_memory_desc_init_by_tag(&b, 2, dims, dnnl_bf16, dnnl_ab);
  dnnl_memory_desc_init_by_tag(&c, 2, dims, dnnl_f32, dnnl_ab);
  dnnl_matmul_desc_t desc;
  dnnl_matmul_desc_init(&desc, &a, &b, nullptr, &c);
  dnnl_primitive_desc_t pd = nullptr;
  std::string kernel = "none";
  if (dnnl_primitive_desc_create(&pd, &desc, nullptr, engine, nullptr) == dnnl_success) {
    const char* info = nullptr;
    if (dnnl_primitive_desc_query(pd, dnnl_query_impl_info_str, 0, &info) == dnnl_success &&
        info != nullptr) {
      kernel = info;
    }
    dnnl_primitive_desc_destroy(pd);
  }
  dnnl_engine_destroy(engine);
  return kernel;
}

int bf16_without_matrix_engine_scopes = 0;

}  // namespace

std::string PrecisionUnsupportedReason(Precision precision) {
  if (precision == Precision::kF32) return "";
  // Without AMX, oneDNN's bf16 matmuls run on AVX-512 or reference kernels that are slower
  // than float32 (gemm:jit on an AVX-512 Skylake without AVX512_BF16: ~3x dnnl_sgemm's time
  // at 64x256x256), so the setting would only change the numbers: refuse instead.
  static const std::string kernel = Bf16MatmulKernel();
  if (kernel.find("amx") != std::string::npos) return "";
  if (bf16_without_matrix_engine_scopes > 0 && kernel != "none") return "";
  std::string reason = "engine.precision = \"" + ToString(precision) +
                       "\" needs the CPU's AMX matrix engine (amx_bf16, amx_tile), and oneDNN "
                       "picks '" +
                       kernel + "' for bf16 products here";
  if (std::getenv("ONEDNN_MAX_CPU_ISA") != nullptr) {
    reason += " (ONEDNN_MAX_CPU_ISA=" + std::string(std::getenv("ONEDNN_MAX_CPU_ISA")) + ")";
  }
  // one text for every command that trains (the worker, which takes no --set, too)
  return reason +
         "; set engine.precision = \"f32\" (in [training], or --set engine.precision=f32 with "
         "evolve, train, tune or transfer), or run it on a machine with AMX";
}

void RequirePrecisionSupported(Precision precision) {
  const std::string reason = PrecisionUnsupportedReason(precision);
  if (!reason.empty()) throw InputError(reason);
}

ScopedBf16WithoutMatrixEngineForTesting::ScopedBf16WithoutMatrixEngineForTesting() {
  ++bf16_without_matrix_engine_scopes;
}

ScopedBf16WithoutMatrixEngineForTesting::~ScopedBf16WithoutMatrixEngineForTesting() {
  --bf16_without_matrix_engine_scopes;
}

}  // namespace metapg
