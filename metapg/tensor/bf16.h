#pragma once

// bfloat16 operands for the matrix engine: rounding float32 to bf16 (round to nearest even,
// as the CPU's vcvtneps2bf16 does: denormal inputs count as zero, NaN stays NaN) and the
// split of a float into a high and a low bf16 part for the three-pass product (bf16x3).

#include <cstddef>
#include <cstdint>

namespace metapg {

using Bf16 = uint16_t;

Bf16 RoundToBf16(float x);
float Bf16ToFloat(Bf16 b);

// Where ToBf16Parts writes: hi (and a second copy of hi, hi_copy) and lo = bf16(x − hi), each
// a rows×cols block at row stride dst_ld. Any of hi_copy and lo may be null.
struct Bf16Parts {
  Bf16* hi = nullptr;
  Bf16* hi_copy = nullptr;
  Bf16* lo = nullptr;
  int dst_ld = 0;
};

// Rounds the rows×cols block src (row stride ld) into parts. Vectorized with AVX-512 BF16
// where the CPU has it; the scalar path gives the same bits.
void ToBf16Parts(const float* src, int rows, int cols, int ld, const Bf16Parts& parts);

// Rounds n contiguous floats into dst [n] (ToBf16Parts' rounding; n < 2^31).
void ToBf16(const float* src, size_t n, Bf16* dst);

}  // namespace metapg
