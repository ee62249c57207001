#include "metapg/tensor/bf16.h"

#include <immintrin.h>

#include <cstring>

namespace metapg {

Bf16 RoundToBf16(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const uint32_t exponent = bits & 0x7f800000u;
  if (exponent == 0) return static_cast<Bf16>((bits >> 16) & 0x8000u);  // zero, denormal: ±0
  if (exponent == 0x7f800000u && (bits & 0x007fffffu) != 0) {
    return static_cast<Bf16>((bits >> 16) | 0x0040u);  // NaN: quiet, sign and payload top
  }
  const uint32_t rounding = 0x7fffu + ((bits >> 16) & 1u);  // to nearest, ties to even
  return static_cast<Bf16>((bits + rounding) >> 16);
}

float Bf16ToFloat(Bf16 b) {
  const uint32_t bits = static_cast<uint32_t>(b) << 16;
  float x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

namespace {

void ToBf16PartsScalar(const float* src, int rows, int cols, int ld, const Bf16Parts& parts) {
  for (int r = 0; r < rows; ++r) {
    const float* row = src + static_cast<size_t>(r) * ld;
    const size_t out = static_cast<size_t>(r) * parts.dst_ld;
    for (int j = 0; j < cols; ++j) {
      const Bf16 hi = RoundToBf16(row[j]);
      parts.hi[out + j] = hi;
      if (parts.hi_copy != nullptr) parts.hi_copy[out + j] = hi;
      if (parts.lo != nullptr) parts.lo[out + j] = RoundToBf16(row[j] - Bf16ToFloat(hi));
    }
  }
}

#define METAPG_AVX512_BF16 __attribute__((target("avx512f,avx512bw,avx512vl,avx512bf16")))

// GCC 12 warns that _mm512_cvtepu16_epi32's own undefined-vector placeholder "may be used
// uninitialized" (a false positive inside the intrinsic); the pragma changes no code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

// Converts 16 floats (the lanes in mask) at column j of output row offset `out`.
METAPG_AVX512_BF16 inline void Convert16(__m512 x, __mmask16 mask, size_t at,
                                         const Bf16Parts& parts) {
  const __m256i hi = reinterpret_cast<__m256i>(_mm512_cvtneps_pbh(x));
  _mm256_mask_storeu_epi16(parts.hi + at, mask, hi);
  if (parts.hi_copy != nullptr) _mm256_mask_storeu_epi16(parts.hi_copy + at, mask, hi);
  if (parts.lo != nullptr) {
    // bf16 -> float is a 16-bit shift left.
    const __m512 hi_f = _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_cvtepu16_epi32(hi), 16));
    const __m256i lo = reinterpret_cast<__m256i>(_mm512_cvtneps_pbh(_mm512_sub_ps(x, hi_f)));
    _mm256_mask_storeu_epi16(parts.lo + at, mask, lo);
  }
}

// Convert16 for all 16 lanes, with plain stores.
METAPG_AVX512_BF16 inline void Convert16Full(__m512 x, size_t at, const Bf16Parts& parts) {
  const __m256i hi = reinterpret_cast<__m256i>(_mm512_cvtneps_pbh(x));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(parts.hi + at), hi);
  if (parts.hi_copy != nullptr) {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(parts.hi_copy + at), hi);
  }
  if (parts.lo != nullptr) {
    const __m512 hi_f = _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_cvtepu16_epi32(hi), 16));
    const __m256i lo = reinterpret_cast<__m256i>(_mm512_cvtneps_pbh(_mm512_sub_ps(x, hi_f)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(parts.lo + at), lo);
  }
}

// The high part alone (bf16 operands): 32 floats a conversion and one 64-byte store, about
// twice the rate of Convert16Full's per-16 path.
METAPG_AVX512_BF16 void ToBf16HighAvx512(const float* src, int rows, int cols, int ld, Bf16* dst,
                                         int dst_ld) {
  const int body32 = cols - cols % 32;
  for (int r = 0; r < rows; ++r) {
    const float* row = src + static_cast<size_t>(r) * ld;
    Bf16* out = dst + static_cast<size_t>(r) * dst_ld;
    for (int j = 0; j < body32; j += 32) {
      // the second argument fills the low 16 lanes.
      const __m512bh pair =
          _mm512_cvtne2ps_pbh(_mm512_loadu_ps(row + j + 16), _mm512_loadu_ps(row + j));
      _mm512_storeu_si512(out + j, reinterpret_cast<__m512i>(pair));
    }
    for (int j = body32; j < cols; j += 16) {
      const int left = cols - j;
      const __mmask16 mask =
          left >= 16 ? static_cast<__mmask16>(0xffff) : static_cast<__mmask16>((1u << left) - 1u);
      const __m256i hi =
          reinterpret_cast<__m256i>(_mm512_cvtneps_pbh(_mm512_maskz_loadu_ps(mask, row + j)));
      _mm256_mask_storeu_epi16(out + j, mask, hi);
    }
  }
}

METAPG_AVX512_BF16 void ToBf16PartsAvx512(const float* src, int rows, int cols, int ld,
                                          const Bf16Parts& parts) {
  if (parts.hi_copy == nullptr && parts.lo == nullptr) {
    ToBf16HighAvx512(src, rows, cols, ld, parts.hi, parts.dst_ld);
    return;
  }
  const int body = cols - cols % 16;
  const __mmask16 tail = static_cast<__mmask16>((1u << (cols % 16)) - 1u);
  for (int r = 0; r < rows; ++r) {
    const float* row = src + static_cast<size_t>(r) * ld;
    const size_t out = static_cast<size_t>(r) * parts.dst_ld;
    for (int j = 0; j < body; j += 16) Convert16Full(_mm512_loadu_ps(row + j), out + j, parts);
    if (tail != 0) Convert16(_mm512_maskz_loadu_ps(tail, row + body), tail, out + body, parts);
  }
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#undef METAPG_AVX512_BF16

bool HasAvx512Bf16() {
  static const bool has = __builtin_cpu_supports("avx512bf16") &&
                          __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
  return has;
}

}  // namespace

void ToBf16Parts(const float* src, int rows, int cols, int ld, const Bf16Parts& parts) {
  if (HasAvx512Bf16()) {
    ToBf16PartsAvx512(src, rows, cols, ld, parts);
  } else {
    ToBf16PartsScalar(src, rows, cols, ld, parts);
  }
}

void ToBf16(const float* src, size_t n, Bf16* dst) {
  ToBf16Parts(src, 1, static_cast<int>(n), static_cast<int>(n), {dst, nullptr, nullptr, 0});
}

}  // namespace metapg
