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

std::string QueryBf16MatmulKernel() {
  dnnl_engine_t engine = nullptr;
  if (dnnl_engine_create(&engine, dnnl_cpu, 0) != dnnl_success) return "none";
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

bool Contains(std::string_view text, std::string_view part) {
  return text.find(part) != std::string_view::npos;
}

int bf16_on_any_kernel_scopes = 0;

}  // namespace

Bf16KernelClass ClassifyBf16Kernel(std::string_view implementation) {
  if (implementation.empty() || implementation == "none") return Bf16KernelClass::kNone;
  if (Contains(implementation, "amx")) return Bf16KernelClass::kMatrixEngine;
  // a brgemm kernel for an ISA that has AVX512_BF16 (avx512_core_fp16 and AVX10 include it).
  // gemm:jit names no ISA, and on AVX512_BF16 CPUs oneDNN 2.6 picks brgemm, so it is taken
  // as the emulation it is on Skylake-SP.
  if (implementation.substr(0, 4) == "brg:" &&
      (Contains(implementation, "avx512_core_bf16") ||
       Contains(implementation, "avx512_core_fp16") || Contains(implementation, "avx10"))) {
    return Bf16KernelClass::kNativeDotProduct;
  }
  return Bf16KernelClass::kEmulated;
}

const std::string& Bf16MatmulKernelHere() {
  static const std::string kernel = QueryBf16MatmulKernel();
  return kernel;
}

std::string PrecisionRefusal(Precision precision, std::string_view kernel,
                             std::string_view isa_cap) {
  if (precision == Precision::kF32) return "";
  const Bf16KernelClass kind = ClassifyBf16Kernel(kernel);
  if (kind == Bf16KernelClass::kMatrixEngine) return "";
  if (precision == Precision::kBf16 && kind == Bf16KernelClass::kNativeDotProduct) return "";
  const bool triple = precision == Precision::kBf16x3;
  std::string reason = "engine.precision = \"" + ToString(precision) + "\" needs " +
                       (triple ? "the CPU's AMX matrix engine (amx_bf16, amx_tile)"
                               : "a CPU that multiplies bf16 natively (avx512_bf16, or AMX)");
  // what runs here instead: bf16 where the kernel is native, else f32
  const bool native = kind == Bf16KernelClass::kNativeDotProduct;
  if (native) {
    // measured on AMD Zen 5 (docs/PERFORMANCE.md): bf16x3 0.6x f32's updates/s, bf16 1.4x
    reason += ", and oneDNN picks '" + std::string(kernel) +
              "' here (AVX512_BF16 without AMX), where the three bf16 passes are slower than "
              "f32 (0.6x on AMD Zen 5)";
  } else if (kind == Bf16KernelClass::kNone) {
    reason += ", and oneDNN has no bf16 matmul here";
  } else {
    reason += ", and oneDNN picks '" + std::string(kernel) +
              "' for bf16 products here, which emulates them (slower than f32)";
  }
  if (!isa_cap.empty()) reason += " (ONEDNN_MAX_CPU_ISA=" + std::string(isa_cap) + ")";
  const std::string choice = native ? "bf16" : "f32";
  // one text for every command that trains (the worker, which takes no --set, too)
  return reason + "; set engine.precision = \"" + choice +
         "\" (in [training], or --set engine.precision=" + choice +
         " with evolve, train, tune or transfer), or run it on a machine with " +
         (triple ? "AMX" : "AVX512_BF16 or AMX");
}

std::string PrecisionUnsupportedReason(Precision precision) {
  if (precision == Precision::kF32) return "";
  const std::string& kernel = Bf16MatmulKernelHere();
  if (bf16_on_any_kernel_scopes > 0 && ClassifyBf16Kernel(kernel) != Bf16KernelClass::kNone) {
    return "";
  }
  const char* cap = std::getenv("ONEDNN_MAX_CPU_ISA");
  return PrecisionRefusal(precision, kernel, cap == nullptr ? "" : cap);
}

void RequirePrecisionSupported(Precision precision) {
  const std::string reason = PrecisionUnsupportedReason(precision);
  if (!reason.empty()) throw InputError(reason);
}

ScopedBf16OnAnyKernelForTesting::ScopedBf16OnAnyKernelForTesting() { ++bf16_on_any_kernel_scopes; }

ScopedBf16OnAnyKernelForTesting::~ScopedBf16OnAnyKernelForTesting() { --bf16_on_any_kernel_scopes; }

}  // namespace metapg
