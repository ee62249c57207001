#include "metapg/nn/adam.h"

#include <immintrin.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "metapg/core/check.h"
#include "metapg/nn/polyak.h"

namespace metapg {
namespace {

constexpr uint32_t kExponentMask = 0x7f800000u;

// One pass over the buffer. Built for AVX-512, AVX2 and baseline x86-64, chosen at load time:
// every lane does the same correctly rounded IEEE operations (no contraction into FMA, see
// CMakeLists.txt), so each variant gives bit-identical results.
__attribute__((target_clones("avx512f", "avx2", "default"))) uint32_t AdamLoop(
    size_t n, float b1, float b2, float one_minus_b1, float one_minus_b2, float inv_sqrt_bc2,
    float eps, float neg_step, float* __restrict m, float* __restrict v, float* __restrict p,
    const float* __restrict g, float* __restrict target, float tau) {
  const float keep = 1.0f - tau;
  // an integer OR over "exponent all ones" (inf or NaN) keeps the loop vectorizable, where a
  // float reduction would not be without -ffast-math.
  uint32_t non_finite = 0;
  for (size_t i = 0; i < n; ++i) {
    const float gi = g[i];
    const float mi = m[i] * b1 + one_minus_b1 * gi;  // exp_avg.mul_(β1).add_(g, 1 − β1)
    const float vi =
        v[i] * b2 + one_minus_b2 * gi * gi;  // exp_avg_sq.mul_(β2).addcmul_(g, g, 1 − β2)
    m[i] = mi;
    v[i] = vi;
    // torch divides by sqrt(bc2) here: (v.sqrt() / sqrt(bc2)).add_(ε). The loop is bound by
    // the divider unit (square roots and divisions share it, ~2 cycles an entry on AVX-512
    // with torch's two divisions), so this multiplies by the reciprocal instead: at most one
    // rounding away from torch's denominator, one division fewer (Adam ~160 -> ~125 µs an
    // update at Cartpole sizes, perf).
    const float denom = std::sqrt(vi) * inv_sqrt_bc2 + eps;
    const float pi = p[i] + neg_step * (mi / denom);  // p.addcdiv_(m, denom, −lr / bc1)
    p[i] = pi;
    // the Polyak update while p[i] is in a register (the compiler unswitches the loop on
    // target).
    if (target != nullptr) target[i] = PolyakMix(target[i], pi, keep, tau);
    uint32_t bits;
    std::memcpy(&bits, &pi, sizeof(bits));
    non_finite |= (bits & kExponentMask) == kExponentMask;
  }
  return non_finite;
}

// kEstimate: the same moments (the same IEEE multiplies and adds, so bit for bit kIeee's),
// then the denominator and its reciprocal from the 14-bit estimates vrsqrt14ps / vrcp14ps,
// each refined by one Newton step to about float accuracy. Those take ~2 cycles a vector where
// the IEEE square root and division take ~10-12 each on the shared divider, which bound
// kIeee's loop. The estimates are specified bit for bit by the instruction set, so every
// AVX-512 CPU gives the same numbers. A vector holding a second moment outside
// {0} ∪ [FLT_MIN, FLT_MAX] (inf or NaN after a blow-up, a denormal without DAZ) takes the
// IEEE formula instead, so a blow-up is reported exactly as kIeee reports it.
// GCC 12 warns "__Y may be used uninitialized" inside the masked-load intrinsics (a false
// positive); the pragma changes no code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
struct AdamVectorConstants {
  __m512 b1, b2, a1, a2, inv_sqrt_bc2, eps, neg_step, keep, tau, half, one, zero, smallest, largest;
  __m512i exponent;
};

// Loads and stores of one vector; kTail masks them to the lanes in k.
template <bool kTail>
__attribute__((target("avx512f"), always_inline)) inline __m512 Load(__mmask16 k, const float* x) {
  return kTail ? _mm512_maskz_loadu_ps(k, x) : _mm512_loadu_ps(x);
}
template <bool kTail>
__attribute__((target("avx512f"), always_inline)) inline void Store(__mmask16 k, float* x,
                                                                    __m512 y) {
  if (kTail) {
    _mm512_mask_storeu_ps(x, k, y);
  } else {
    _mm512_storeu_ps(x, y);
  }
}

// One vector of 16 parameters; kTail masks its loads and stores to the lanes in k.
template <bool kTail>
__attribute__((target("avx512f"), always_inline)) inline __mmask16 AdamVectorEstimate(
    __mmask16 k, const AdamVectorConstants& c, float* __restrict m, float* __restrict v,
    float* __restrict p, const float* __restrict g, float* __restrict target) {
  const __m512 gi = Load<kTail>(k, g);
  const __m512 mi = _mm512_add_ps(_mm512_mul_ps(Load<kTail>(k, m), c.b1), _mm512_mul_ps(c.a1, gi));
  const __m512 vi = _mm512_add_ps(_mm512_mul_ps(Load<kTail>(k, v), c.b2),
                                  _mm512_mul_ps(_mm512_mul_ps(c.a2, gi), gi));
  Store<kTail>(k, m, mi);
  Store<kTail>(k, v, vi);
  const __mmask16 ordinary =
      _mm512_cmp_ps_mask(vi, c.zero, _CMP_EQ_OQ) | (_mm512_cmp_ps_mask(vi, c.smallest, _CMP_GE_OQ) &
                                                    _mm512_cmp_ps_mask(vi, c.largest, _CMP_LE_OQ));
  __m512 update;
  if (ordinary == 0xffff) [[likely]] {
    // sqrt(v) = v·r with r ≈ 1/sqrt(v); the floor at FLT_MIN keeps r finite at v = 0, where
    // v·r is then exactly 0. One Newton step: s += s·(1/2 − s·r/2).
    const __m512 r = _mm512_rsqrt14_ps(_mm512_max_ps(vi, c.smallest));
    const __m512 s = _mm512_mul_ps(vi, r);
    const __m512 e = _mm512_fnmadd_ps(s, _mm512_mul_ps(c.half, r), c.half);
    const __m512 denom = _mm512_fmadd_ps(_mm512_fmadd_ps(s, e, s), c.inv_sqrt_bc2, c.eps);
    // 1/denom (≥ ε > 0, finite): q ≈ 1/d, one Newton step q += q·(1 − d·q).
    const __m512 q0 = _mm512_rcp14_ps(denom);
    const __m512 q = _mm512_fmadd_ps(q0, _mm512_fnmadd_ps(denom, q0, c.one), q0);
    update = _mm512_mul_ps(mi, q);
  } else {
    update =
        _mm512_div_ps(mi, _mm512_add_ps(_mm512_mul_ps(_mm512_sqrt_ps(vi), c.inv_sqrt_bc2), c.eps));
  }
  const __m512 pi = _mm512_add_ps(Load<kTail>(k, p), _mm512_mul_ps(c.neg_step, update));
  Store<kTail>(k, p, pi);
  if (target != nullptr) {
    // PolyakMix's arithmetic, the same two products and sum.
    Store<kTail>(
        k, target,
        _mm512_add_ps(_mm512_mul_ps(c.keep, Load<kTail>(k, target)), _mm512_mul_ps(c.tau, pi)));
  }
  return _mm512_mask_cmpeq_epi32_mask(k, _mm512_and_si512(_mm512_castps_si512(pi), c.exponent),
                                      c.exponent);
}

__attribute__((target("avx512f"))) uint32_t AdamLoopEstimate(
    size_t n, float b1, float b2, float one_minus_b1, float one_minus_b2, float inv_sqrt_bc2,
    float eps, float neg_step, float* __restrict m, float* __restrict v, float* __restrict p,
    const float* __restrict g, float* __restrict target, float tau) {
  const AdamVectorConstants c{
      .b1 = _mm512_set1_ps(b1),
      .b2 = _mm512_set1_ps(b2),
      .a1 = _mm512_set1_ps(one_minus_b1),
      .a2 = _mm512_set1_ps(one_minus_b2),
      .inv_sqrt_bc2 = _mm512_set1_ps(inv_sqrt_bc2),
      .eps = _mm512_set1_ps(eps),
      .neg_step = _mm512_set1_ps(neg_step),
      .keep = _mm512_set1_ps(1.0f - tau),
      .tau = _mm512_set1_ps(tau),
      .half = _mm512_set1_ps(0.5f),
      .one = _mm512_set1_ps(1.0f),
      .zero = _mm512_setzero_ps(),
      .smallest = _mm512_set1_ps(FLT_MIN),
      .largest = _mm512_set1_ps(FLT_MAX),
      .exponent = _mm512_set1_epi32(static_cast<int>(kExponentMask)),
  };
  __mmask16 non_finite = 0;
  const size_t body = n - n % 16;
  for (size_t i = 0; i < body; i += 16) {
    non_finite |= AdamVectorEstimate<false>(0xffff, c, m + i, v + i, p + i, g + i,
                                            target == nullptr ? nullptr : target + i);
  }
  if (body < n) {
    non_finite |=
        AdamVectorEstimate<true>(_cvtu32_mask16((1u << (n - body)) - 1), c, m + body, v + body,
                                 p + body, g + body, target == nullptr ? nullptr : target + body);
  }
  return non_finite;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

}  // namespace

Adam::Adam(size_t n, AdamOptions options)
    : n_(n), options_(options), m_(1, static_cast<int>(n)), v_(1, static_cast<int>(n)) {
  METAPG_CHECK(n < (size_t{1} << 31)) << "Adam buffer of " << n << " parameters";
}

bool Adam::Step(float* params, const float* grads) { return Step(params, grads, nullptr, 0.0f); }

bool Adam::Step(float* params, const float* grads, float* polyak_target, float tau) {
  ++step_;
  // The scalars as torch forms them: bias corrections and step size in double, each then
  // rounded to float where it meets a float tensor (LibTorch's scalar arguments).
  const double beta1 = options_.beta1, beta2 = options_.beta2;
  const double bias_correction1 = 1.0 - std::pow(beta1, static_cast<double>(step_));
  const double bias_correction2 = 1.0 - std::pow(beta2, static_cast<double>(step_));
  const float b1 = options_.beta1, b2 = options_.beta2;
  const float one_minus_b1 = static_cast<float>(1.0 - beta1);
  const float one_minus_b2 = static_cast<float>(1.0 - beta2);
  const float inv_sqrt_bc2 = static_cast<float>(1.0 / std::sqrt(bias_correction2));
  const float eps = options_.epsilon;
  const float neg_step = static_cast<float>(-(options_.learning_rate / bias_correction1));
  // The estimates' loop exists for AVX-512 only; elsewhere kEstimate is kIeee (the reduced
  // precisions that choose it need AMX, so every CPU that runs them has AVX-512).
  static const bool has_avx512 = __builtin_cpu_supports("avx512f");
  const bool estimate = options_.arithmetic == AdamArithmetic::kEstimate && has_avx512;
  return (estimate ? AdamLoopEstimate : AdamLoop)(n_, b1, b2, one_minus_b1, one_minus_b2,
                                                  inv_sqrt_bc2, eps, neg_step, m_.data(), v_.data(),
                                                  params, grads, polyak_target, tau) == 0;
}

}  // namespace metapg
