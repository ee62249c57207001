#pragma once

// The target-network update of SAC (ACME's learning.py): target = (1 − τ)·target + τ·online,
// as one multiply-add loop (LibTorch's lerp_ ran 6× slower for this).

#include <cstddef>

namespace metapg {

// online and target hold n parameters each; they must not overlap.
void PolyakUpdate(const float* online, float* target, size_t n, float tau);

}  // namespace metapg
