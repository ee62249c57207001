#include "metapg/nn/tanh_gaussian_vector.h"

#include <immintrin.h>

#define METAPG_AVX512 __attribute__((target("avx512f")))

// glibc's libmvec, 16 floats at a time (the AVX-512 variants, "e" in the vector ABI's names);
// declared AVX-512 so that clang passes their __m512 arguments in zmm registers too.
extern "C" {
METAPG_AVX512 __m512 _ZGVeN16v_expf(__m512);
METAPG_AVX512 __m512 _ZGVeN16v_logf(__m512);
METAPG_AVX512 __m512 _ZGVeN16v_log1pf(__m512);
METAPG_AVX512 __m512 _ZGVeN16v_tanhf(__m512);
METAPG_AVX512 __m512 _ZGVeN16v_atanhf(__m512);
}

namespace metapg::vector_head {
namespace {

constexpr float kLog2 = 0.69314718055994530942f;
constexpr float kHalfLog2Pi = 0.91893853320467274178f;

METAPG_AVX512 __mmask16 TailMask(int n) {
  return n >= 16 ? static_cast<__mmask16>(0xffff) : static_cast<__mmask16>((1u << n) - 1u);
}

// masked loads fill the unused lanes with `fill` (a value every function accepts).
METAPG_AVX512 __m512 Load(const float* p, __mmask16 m, float fill) {
  return _mm512_mask_loadu_ps(_mm512_set1_ps(fill), m, p);
}

// max(x, 0) + log1p(exp(-|x|)), as the scalar Softplus.
METAPG_AVX512 __m512 Softplus(__m512 x) {
  const __m512 abs = _mm512_abs_ps(x);
  const __m512 e = _ZGVeN16v_expf(_mm512_sub_ps(_mm512_setzero_ps(), abs));
  return _mm512_add_ps(_mm512_maskz_max_ps(static_cast<__mmask16>(0xffff), x, _mm512_setzero_ps()),
                       _ZGVeN16v_log1pf(e));
}

}  // namespace

thread_local int double_head_scopes = 0;

ScopedDoubleHeadForBenchmark::ScopedDoubleHeadForBenchmark() { ++double_head_scopes; }
ScopedDoubleHeadForBenchmark::~ScopedDoubleHeadForBenchmark() { --double_head_scopes; }
bool EnabledOnThisThread() { return double_head_scopes == 0; }

bool Available() {
  static const bool has = __builtin_cpu_supports("avx512f");
  return has;
}

METAPG_AVX512 void SoftplusPlus(const float* x, int n, float add, float* out) {
  const __m512 shift = _mm512_set1_ps(add);
  for (int i = 0; i < n; i += 16) {
    const __mmask16 m = TailMask(n - i);
    _mm512_mask_storeu_ps(out + i, m, _mm512_add_ps(Softplus(Load(x + i, m, 0.0f)), shift));
  }
}

METAPG_AVX512 void Sigmoid(const float* x, int n, float* out) {
  // 1 / (1 + exp(-x)), with exp's overflow to inf giving 0 as it should
  const __m512 one = _mm512_set1_ps(1.0f);
  for (int i = 0; i < n; i += 16) {
    const __mmask16 m = TailMask(n - i);
    const __m512 e = _ZGVeN16v_expf(_mm512_sub_ps(_mm512_setzero_ps(), Load(x + i, m, 0.0f)));
    _mm512_mask_storeu_ps(out + i, m, _mm512_div_ps(one, _mm512_add_ps(one, e)));
  }
}

METAPG_AVX512 void Sample(const float* loc, const float* scale, const float* noise, int n,
                          float* action) {
  for (int i = 0; i < n; i += 16) {
    const __mmask16 m = TailMask(n - i);
    const __m512 u =
        _mm512_fmadd_ps(Load(scale + i, m, 1.0f), Load(noise + i, m, 0.0f), Load(loc + i, m, 0.0f));
    _mm512_mask_storeu_ps(action + i, m, _ZGVeN16v_tanhf(u));
  }
}

namespace {

struct Inside {
  __m512 a, u, z, inv_s, s;
  __mmask16 tail;
};

// atanh of the action and z = (u - loc) / scale; tail lanes (|a| >= clip, or NaN) are
// computed at a = 0 so that nothing there can fault, and flagged.
METAPG_AVX512 Inside Prepare(const float* loc, const float* scale, const float* action, __mmask16 m,
                             float clip) {
  Inside v;
  const __m512 raw = Load(action, m, 0.0f);
  const __mmask16 inside =
      _mm512_mask_cmp_ps_mask(m, _mm512_abs_ps(raw), _mm512_set1_ps(clip), _CMP_LT_OQ);
  v.tail = static_cast<__mmask16>(m & ~inside);
  v.a = _mm512_maskz_mov_ps(inside, raw);
  v.s = Load(scale, m, 1.0f);
  v.inv_s = _mm512_div_ps(_mm512_set1_ps(1.0f), v.s);
  v.u = _ZGVeN16v_atanhf(v.a);
  v.z = _mm512_mul_ps(_mm512_sub_ps(v.u, Load(loc, m, 0.0f)), v.inv_s);
  return v;
}

METAPG_AVX512 void StoreTail(__mmask16 tail, int count, uint8_t* in_tail) {
  for (int j = 0; j < count; ++j) in_tail[j] = static_cast<uint8_t>((tail >> j) & 1u);
}

}  // namespace

METAPG_AVX512 void InsideLogProb(const float* loc, const float* scale, const float* action, int n,
                                 float clip, float* term, uint8_t* in_tail) {
  for (int i = 0; i < n; i += 16) {
    const __mmask16 m = TailMask(n - i);
    const Inside v = Prepare(loc + i, scale + i, action + i, m, clip);
    // log_det = 2 (log 2 - u - softplus(-2u))
    const __m512 minus_two_u = _mm512_mul_ps(_mm512_set1_ps(-2.0f), v.u);
    const __m512 log_det = _mm512_mul_ps(
        _mm512_set1_ps(2.0f),
        _mm512_sub_ps(_mm512_sub_ps(_mm512_set1_ps(kLog2), v.u), Softplus(minus_two_u)));
    // -z^2 / 2 - log(scale) - log(2 pi) / 2 - log_det
    __m512 t = _mm512_mul_ps(_mm512_set1_ps(-0.5f), _mm512_mul_ps(v.z, v.z));
    t = _mm512_sub_ps(t, _ZGVeN16v_logf(v.s));
    t = _mm512_sub_ps(t, _mm512_set1_ps(kHalfLog2Pi));
    t = _mm512_sub_ps(t, log_det);
    _mm512_mask_storeu_ps(term + i, m, t);
    StoreTail(v.tail, n - i < 16 ? n - i : 16, in_tail + i);
  }
}

METAPG_AVX512 void InsideLogProbGradients(const float* loc, const float* scale, const float* action,
                                          int n, float clip, float* g_loc, float* g_scale,
                                          float* g_action, uint8_t* in_tail) {
  const __m512 one = _mm512_set1_ps(1.0f);
  for (int i = 0; i < n; i += 16) {
    const __mmask16 m = TailMask(n - i);
    const Inside v = Prepare(loc + i, scale + i, action + i, m, clip);
    const __m512 z_over_s = _mm512_mul_ps(v.z, v.inv_s);
    _mm512_mask_storeu_ps(g_loc + i, m, z_over_s);
    _mm512_mask_storeu_ps(g_scale + i, m, _mm512_mul_ps(_mm512_fmsub_ps(v.z, v.z, one), v.inv_s));
    // d/du of the log-density is -z/s + 2 tanh(u), and du/da = 1 / (1 - a^2)
    const __m512 d_u =
        _mm512_fmadd_ps(_mm512_set1_ps(2.0f), v.a, _mm512_sub_ps(_mm512_setzero_ps(), z_over_s));
    const __m512 one_minus_a2 = _mm512_fnmadd_ps(v.a, v.a, one);
    _mm512_mask_storeu_ps(g_action + i, m, _mm512_div_ps(d_u, one_minus_a2));
    StoreTail(v.tail, n - i < 16 ? n - i : 16, in_tail + i);
  }
}

#undef METAPG_AVX512

}  // namespace metapg::vector_head
