#pragma once

// The target-network update of SAC (ACME's learning.py): target = (1 − τ)·target + τ·online,
// as one multiply-add loop (LibTorch's lerp_ ran 6× slower for this).

#include <cstddef>

namespace metapg {

// One parameter's update, the single definition of the arithmetic (PolyakUpdate and the
// fused step in adam.cc use it; both files are compiled without FMA contraction, so the two
// agree bit for bit). keep is 1 − τ.
inline float PolyakMix(float target, float online, float keep, float tau) {
  return keep * target + tau * online;
}

// online and target hold n parameters each; they must not overlap.
void PolyakUpdate(const float* online, float* target, size_t n, float tau);

}  // namespace metapg
