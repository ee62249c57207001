#pragma once

// How the training engine runs its matrix products (DESIGN: "precision is an engine setting,
// not a second engine"). Parameters, gradients, Adam, Polyak and every element-wise op are
// float32 in every precision; only the operands of the wide products change.
//
//   kF32     dnnl_sgemm, IEEE float32 (the reference path).
//   kBf16x3  each operand split into bf16 high and low parts, hi·hi + hi·lo + lo·hi
//            accumulated in float32 on the CPU's matrix engine (AMX): near-float32 accuracy
//            (JAX's Precision.HIGH).
//   kBf16    operands rounded to bf16, float32 accumulation and output (TPUs' default for
//            float32 matmuls).

#include <string>
#include <string_view>

namespace metapg {

enum class Precision { kF32, kBf16x3, kBf16 };

// "f32", "bf16x3", "bf16"; throws InputError naming the known ones.
Precision ParsePrecision(std::string_view name);
std::string ToString(Precision precision);

// Empty when this process can run products in `precision` (f32 always can); otherwise one
// line saying why not, e.g. that the CPU, or ONEDNN_MAX_CPU_ISA, leaves oneDNN without AMX.
std::string PrecisionUnsupportedReason(Precision precision);

// Throws InputError with PrecisionUnsupportedReason when it is not empty.
void RequirePrecisionSupported(Precision precision);

// Tests only: while one lives, the reduced precisions also run where oneDNN has bf16 matmul
// kernels but no AMX ones (AVX-512 or reference kernels: the same bf16 operands and float32
// accumulation, several times slower than f32, which is why users are refused there),
// so that their numbers are checked on every machine. Scopes nest; not for concurrent use.
class ScopedBf16WithoutMatrixEngineForTesting {
 public:
  ScopedBf16WithoutMatrixEngineForTesting();
  ~ScopedBf16WithoutMatrixEngineForTesting();
  ScopedBf16WithoutMatrixEngineForTesting(const ScopedBf16WithoutMatrixEngineForTesting&) = delete;
  ScopedBf16WithoutMatrixEngineForTesting& operator=(
      const ScopedBf16WithoutMatrixEngineForTesting&) = delete;
};

}  // namespace metapg
