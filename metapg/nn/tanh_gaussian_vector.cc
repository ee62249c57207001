#include "metapg/nn/tanh_gaussian_vector.h"

#include <immintrin.h>

#include "metapg/nn/tanh_gaussian.h"

namespace metapg::vector_head {
namespace {

thread_local int scalar_head_scopes = 0;
thread_local int64_t vector_calls = 0;

}  // namespace

bool Available() {
  static const bool has = __builtin_cpu_supports("avx512f");
  return has;
}

ScopedScalarHead::ScopedScalarHead() { ++scalar_head_scopes; }
ScopedScalarHead::~ScopedScalarHead() { --scalar_head_scopes; }
bool EnabledOnThisThread() { return scalar_head_scopes == 0; }

int64_t VectorCallsOnThisThread() { return vector_calls; }
void CountVectorCall() { ++vector_calls; }

// Everything below runs only where Available(): AVX-512F code, and the libmvec declarations
// whose zmm arguments need it.
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f")
#endif
// GCC 12 warns inside its own intrinsics (the undefined upper lanes of a cast or a convert).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// glibc's libmvec, 8 doubles at a time (the AVX-512 variants, "e" in the vector ABI's names).
extern "C" {
__m512d _ZGVeN8v_exp(__m512d);
__m512d _ZGVeN8v_log(__m512d);
__m512d _ZGVeN8v_log1p(__m512d);
__m512d _ZGVeN8v_tanh(__m512d);
__m512d _ZGVeN8v_atanh(__m512d);
}

namespace {

constexpr double kLog2 = 0.69314718055994530942;
constexpr double kHalfLog2Pi = 0.91893853320467274178;

__mmask8 TailMask(int n) {
  return n >= 8 ? static_cast<__mmask8>(0xff) : static_cast<__mmask8>((1u << n) - 1u);
}

// Up to 8 floats widened to double (exactly); masked-out lanes read `fill`, a value that every
// function here accepts.
__m512d Load(const float* p, __mmask8 m, float fill) {
  const __m512 v = _mm512_mask_loadu_ps(_mm512_set1_ps(fill), static_cast<__mmask16>(m), p);
  return _mm512_cvtps_pd(_mm512_castps512_ps256(v));
}

// Rounds to float as static_cast<float> does (the MXCSR's rounding, nearest by default).
void StoreFloat(float* p, __mmask8 m, __m512d v) {
  _mm512_mask_storeu_ps(p, static_cast<__mmask16>(m), _mm512_castps256_ps512(_mm512_cvtpd_ps(v)));
}

__m512d Set(double x) { return _mm512_set1_pd(x); }

// -|x|: the sign bit set, as the scalar -std::fabs(x).
__m512d MinusAbs(__m512d x) {
  return _mm512_castsi512_pd(_mm512_or_si512(_mm512_castpd_si512(x), _mm512_set1_epi64(INT64_MIN)));
}

// -x, exactly (the sign bit flipped, as the scalar unary minus).
__m512d Negate(__m512d x) {
  return _mm512_castsi512_pd(
      _mm512_xor_si512(_mm512_castpd_si512(x), _mm512_set1_epi64(INT64_MIN)));
}

// std::fmax(x, 0.0) + std::log1p(std::exp(-std::fabs(x))): max_pd gives its second operand,
// 0, for a NaN x, as fmax does; the sum is NaN then anyway.
__m512d Softplus(__m512d x) {
  return _mm512_add_pd(_mm512_max_pd(x, _mm512_setzero_pd()),
                       _ZGVeN8v_log1p(_ZGVeN8v_exp(MinusAbs(x))));
}

// The clip test of the scalar path (a <= -clip || a >= clip; false for NaN) within `m`.
__mmask8 TailLanes(__m512d a, __mmask8 m) {
  const __m512d clip = Set(kLogProbClip);
  return _mm512_mask_cmp_pd_mask(m, a, Negate(clip), _CMP_LE_OQ) |
         _mm512_mask_cmp_pd_mask(m, a, clip, _CMP_GE_OQ);
}

void StoreTail(__mmask8 tail, int count, uint8_t* in_tail) {
  for (int j = 0; j < count; ++j) in_tail[j] = static_cast<uint8_t>((tail >> j) & 1u);
}

struct Inside {
  __m512d a, u, z, s;
  __mmask8 tail;
};

// a, u = atanh(a) and z = (u - loc) / scale; tail lanes are computed at a = 0 (their values
// are not used) and flagged.
Inside Prepare(const float* loc, const float* scale, const float* action, __mmask8 m) {
  Inside v;
  const __m512d raw = Load(action, m, 0.0f);
  v.tail = TailLanes(raw, m);
  v.a = _mm512_maskz_mov_pd(static_cast<__mmask8>(~v.tail), raw);
  v.s = Load(scale, m, 1.0f);
  v.u = _ZGVeN8v_atanh(v.a);
  v.z = _mm512_div_pd(_mm512_sub_pd(v.u, Load(loc, m, 0.0f)), v.s);
  return v;
}

}  // namespace

void SoftplusPlus(const float* x, int n, float add, float* out) {
  const __m512d shift = Set(add);
  for (int i = 0; i < n; i += 8) {
    const __mmask8 m = TailMask(n - i);
    StoreFloat(out + i, m, _mm512_add_pd(Softplus(Load(x + i, m, 0.0f)), shift));
  }
}

void Sigmoid(const float* x, int n, double* out) {
  const __m512d one = Set(1.0);
  for (int i = 0; i < n; i += 8) {
    const __mmask8 m = TailMask(n - i);
    const __m512d v = Load(x + i, m, 0.0f);
    // the scalar path's exp(-x) for x >= 0, exp(x) otherwise (a NaN too, its bits kept)
    const __mmask8 non_negative = _mm512_cmp_pd_mask(v, _mm512_setzero_pd(), _CMP_GE_OQ);
    const __m512d e = _ZGVeN8v_exp(_mm512_mask_mov_pd(v, non_negative, Negate(v)));
    const __m512d denominator = _mm512_add_pd(one, e);
    const __m512d numerator = _mm512_mask_mov_pd(e, non_negative, one);
    _mm512_mask_storeu_pd(out + i, m, _mm512_div_pd(numerator, denominator));
  }
}

void Sample(const float* loc, const float* scale, const float* noise, int n, float* action) {
  for (int i = 0; i < n; i += 8) {
    const __mmask8 m = TailMask(n - i);
    const __m512d u = _mm512_add_pd(
        Load(loc + i, m, 0.0f), _mm512_mul_pd(Load(scale + i, m, 1.0f), Load(noise + i, m, 0.0f)));
    StoreFloat(action + i, m, _ZGVeN8v_tanh(u));
  }
}

void InsideLogProb(const float* loc, const float* scale, const float* action, int n, double* term,
                   uint8_t* in_tail) {
  for (int i = 0; i < n; i += 8) {
    const __mmask8 m = TailMask(n - i);
    const Inside v = Prepare(loc + i, scale + i, action + i, m);
    // log_det = 2 ((log 2 - u) - softplus(-2 u))
    const __m512d log_det = _mm512_mul_pd(
        Set(2.0),
        _mm512_sub_pd(_mm512_sub_pd(Set(kLog2), v.u), Softplus(_mm512_mul_pd(Set(-2.0), v.u))));
    // (((-0.5 z) z - log(scale)) - log(2 pi) / 2) - log_det
    __m512d t = _mm512_mul_pd(_mm512_mul_pd(Set(-0.5), v.z), v.z);
    t = _mm512_sub_pd(t, _ZGVeN8v_log(v.s));
    t = _mm512_sub_pd(t, Set(kHalfLog2Pi));
    t = _mm512_sub_pd(t, log_det);
    _mm512_mask_storeu_pd(term + i, m, t);
    StoreTail(v.tail, n - i < 8 ? n - i : 8, in_tail + i);
  }
}

void InsideLogProbGradients(const float* loc, const float* scale, const float* action, int n,
                            double* g_loc, double* g_scale, double* g_action, uint8_t* in_tail) {
  const __m512d one = Set(1.0);
  for (int i = 0; i < n; i += 8) {
    const __mmask8 m = TailMask(n - i);
    const Inside v = Prepare(loc + i, scale + i, action + i, m);
    const __m512d z_over_s = _mm512_div_pd(v.z, v.s);
    _mm512_mask_storeu_pd(g_loc + i, m, z_over_s);
    _mm512_mask_storeu_pd(g_scale + i, m,
                          _mm512_div_pd(_mm512_sub_pd(_mm512_mul_pd(v.z, v.z), one), v.s));
    // d/du of the log-density is -z/s + 2 tanh(u), and du/da = 1 / (1 - a^2). The scalar
    // -z / s + 2a compiles to 2a - z/s (the same number; a NaN keeps the same sign too).
    const __m512d d_u = _mm512_sub_pd(_mm512_mul_pd(Set(2.0), v.a), z_over_s);
    const __m512d one_minus_a2 = _mm512_sub_pd(one, _mm512_mul_pd(v.a, v.a));
    _mm512_mask_storeu_pd(g_action + i, m, _mm512_div_pd(d_u, one_minus_a2));
    StoreTail(v.tail, n - i < 8 ? n - i : 8, in_tail + i);
  }
}

#pragma GCC diagnostic pop
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

}  // namespace metapg::vector_head
