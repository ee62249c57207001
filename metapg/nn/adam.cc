#include "metapg/nn/adam.h"

#include <algorithm>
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

}  // namespace

Adam::Adam(size_t n, AdamOptions options)
    : n_(n), options_(options), m_(1, static_cast<int>(n)), v_(1, static_cast<int>(n)) {
  METAPG_CHECK(n < (size_t{1} << 31)) << "Adam buffer of " << n << " parameters";
}

bool Adam::Step(float* params, const float* grads) { return Step(params, grads, nullptr, 0.0f); }

bool Adam::Step(float* params, const float* grads, float* polyak_target, float tau) {
  return Step(params, grads, polyak_target, tau, nullptr, nullptr);
}

bool Adam::Step(float* params, const float* grads, float* polyak_target, float tau,
                Bf16* params_bf16, Bf16* target_bf16) {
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
  if (params_bf16 == nullptr && (polyak_target == nullptr || target_bf16 == nullptr)) {
    return AdamLoop(n_, b1, b2, one_minus_b1, one_minus_b2, inv_sqrt_bc2, eps, neg_step, m_.data(),
                    v_.data(), params, grads, polyak_target, tau) == 0;
  }
  // Each element's arithmetic does not depend on the chunking, so the float results are the
  // single pass's; a chunk's five arrays (20 KB) stay in L1 for the conversions.
  constexpr size_t kChunk = 1024;
  uint32_t non_finite = 0;
  for (size_t begin = 0; begin < n_; begin += kChunk) {
    const size_t count = std::min(kChunk, n_ - begin);
    float* target = polyak_target == nullptr ? nullptr : polyak_target + begin;
    non_finite |=
        AdamLoop(count, b1, b2, one_minus_b1, one_minus_b2, inv_sqrt_bc2, eps, neg_step,
                 m_.data() + begin, v_.data() + begin, params + begin, grads + begin, target, tau);
    if (params_bf16 != nullptr) ToBf16(params + begin, count, params_bf16 + begin);
    if (target != nullptr && target_bf16 != nullptr) {
      ToBf16(target, count, target_bf16 + begin);
    }
  }
  return non_finite == 0;
}

}  // namespace metapg
