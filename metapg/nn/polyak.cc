#include "metapg/nn/polyak.h"

namespace metapg {

void PolyakUpdate(const float* online, float* target, size_t n, float tau) {
  const float keep = 1.0f - tau;
  const float* __restrict x = online;
  float* __restrict y = target;
  for (size_t i = 0; i < n; ++i) y[i] = keep * y[i] + tau * x[i];
}

}  // namespace metapg
