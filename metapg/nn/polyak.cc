#include "metapg/nn/polyak.h"

namespace metapg {

// Clones for AVX-512, AVX2 and baseline x86-64 give identical results (separate multiply and
// add, no contraction: see CMakeLists.txt).
__attribute__((target_clones("avx512f", "avx2", "default"))) void PolyakUpdate(const float* online,
                                                                               float* target,
                                                                               size_t n,
                                                                               float tau) {
  const float keep = 1.0f - tau;
  const float* __restrict x = online;
  float* __restrict y = target;
  for (size_t i = 0; i < n; ++i) y[i] = PolyakMix(y[i], x[i], keep, tau);
}

}  // namespace metapg
