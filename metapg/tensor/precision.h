#pragma once

// How the training engine runs its matrix products (DESIGN: "precision is an engine setting,
// not a second engine"). Parameters, gradients, Adam, Polyak and every element-wise op are
// float32 in every precision; only the operands of the wide products change.
//
//   kF32     dnnl_sgemm, IEEE float32 (the reference path).
//   kBf16x3  each operand split into bf16 high and low parts, hi·hi + hi·lo + lo·hi
//            accumulated in float32: near-float32 accuracy (JAX's Precision.HIGH).
//   kBf16    operands rounded to bf16, float32 accumulation and output (TPUs' default for
//            float32 matmuls).
//
// A reduced precision is offered only where it is a speed-up: where oneDNN multiplies bf16 on
// a native kernel, and only where that kernel makes it faster than f32 (the rule is
// PrecisionRefusal's; the measurements behind it are in docs/PERFORMANCE.md).

#include <string>
#include <string_view>

namespace metapg {

enum class Precision { kF32, kBf16x3, kBf16 };

// "f32", "bf16x3", "bf16"; throws InputError naming the known ones.
Precision ParsePrecision(std::string_view name);
std::string ToString(Precision precision);

// The class of kernel oneDNN runs bf16 products on, read from its implementation string.
enum class Bf16KernelClass {
  // AMX tiles ("brg:avx512_core_amx_bf16"): bf16 and bf16x3 both faster than f32.
  kMatrixEngine,
  // AVX512_BF16's dot product (vdpbf16ps) in a brgemm kernel ("brg:avx512_core_bf16"): bf16
  // ~1.4x f32, but bf16x3's three passes ~0.55x (AMD Zen 5).
  kNativeDotProduct,
  // bf16 emulated with AVX-512 float instructions or reference code ("gemm:jit" on a
  // Skylake-SP without AVX512_BF16, "ref:any"): slower than f32 in every precision.
  kEmulated,
  // no bf16 matmul at all (an ISA below AVX-512, e.g. under ONEDNN_MAX_CPU_ISA=AVX2).
  kNone,
};

// `implementation` is oneDNN's impl_info_str for a bf16 matmul, or "none".
Bf16KernelClass ClassifyBf16Kernel(std::string_view implementation);

// The implementation string oneDNN picks for a small bf16 matmul in this process ("none" when
// it has none): folds in the CPU, ONEDNN_MAX_CPU_ISA and the kernel's grant of AMX tile state.
const std::string& Bf16MatmulKernelHere();

// The rule, as a pure function of the kernel: empty when `precision` runs on `kernel`,
// otherwise one line naming the kernel, the CPU feature it lacks and what to choose instead.
// `isa_cap` is ONEDNN_MAX_CPU_ISA's value, named in the line when not empty.
std::string PrecisionRefusal(Precision precision, std::string_view kernel,
                             std::string_view isa_cap);

// PrecisionRefusal for this process's kernel and ONEDNN_MAX_CPU_ISA (empty for f32 always).
std::string PrecisionUnsupportedReason(Precision precision);

// Throws InputError with PrecisionUnsupportedReason when it is not empty.
void RequirePrecisionSupported(Precision precision);

// Tests only: while one lives, the reduced precisions also run where the rule refuses them
// but oneDNN has some bf16 matmul (emulated kernels, or bf16x3 on AVX512_BF16: the same bf16
// operands and float32 accumulation, only slower, which is why users are refused there), so
// that their numbers are checked on every machine. Scopes nest; not for concurrent use.
class ScopedBf16OnAnyKernelForTesting {
 public:
  ScopedBf16OnAnyKernelForTesting();
  ~ScopedBf16OnAnyKernelForTesting();
  ScopedBf16OnAnyKernelForTesting(const ScopedBf16OnAnyKernelForTesting&) = delete;
  ScopedBf16OnAnyKernelForTesting& operator=(const ScopedBf16OnAnyKernelForTesting&) = delete;
};

}  // namespace metapg
