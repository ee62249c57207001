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

}  // namespace metapg
