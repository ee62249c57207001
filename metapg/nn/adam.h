#pragma once

// Adam over one flat parameter buffer, as torch.optim.Adam computes it (no weight decay, no
// amsgrad), so that our updates agree with PyTorch/LibTorch to float rounding:
//   m = β1·m + (1 − β1)·g
//   v = β2·v + (1 − β2)·g²
//   p -= (lr / bc1) · m / (sqrt(v) / sqrt(bc2) + ε),  bc_i = 1 − β_i^t
// (the division by sqrt(bc2) is a multiplication by its reciprocal here: one rounding apart,
// one division fewer; see adam.cc).
// One fused loop over the buffer per step; the moments are allocated once, Step allocates
// nothing.

#include <cstddef>
#include <cstdint>

#include "metapg/tensor/bf16.h"
#include "metapg/tensor/matrix.h"

namespace metapg {

struct AdamOptions {
  float learning_rate = 3e-4f;
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float epsilon = 1e-8f;
};

class Adam {
 public:
  // Moments for n parameters, zero, at step 0.
  explicit Adam(size_t n, AdamOptions options = {});

  // One update of params [n] from grads [n]. Returns whether every updated parameter is
  // finite (checked in the same pass, so a blow-up is caught at no extra cost).
  bool Step(float* params, const float* grads);
  // The same step, then the Polyak update of polyak_target [n] towards the stepped params
  // (PolyakUpdate's arithmetic, bit for bit) in the same pass: one read of the parameters
  // fewer. A null polyak_target skips it.
  bool Step(float* params, const float* grads, float* polyak_target, float tau);
  // The same step, also writing the bf16 rounding (ToBf16Parts') of the stepped params into
  // params_bf16 [n] and, where polyak_target is given, of the target into target_bf16 [n]
  // (either may be null), chunk by chunk while the values are in cache: a bf16 product engine
  // then reads the weights from there instead of converting them every update. The float
  // results are the other overloads' bit for bit.
  bool Step(float* params, const float* grads, float* polyak_target, float tau, Bf16* params_bf16,
            Bf16* target_bf16);

  size_t size() const { return n_; }
  int64_t step_count() const { return step_; }
  const AdamOptions& options() const { return options_; }
  // For learning-rate schedules (the rollout trainer's linear annealing): later steps use it.
  void set_learning_rate(float learning_rate) { options_.learning_rate = learning_rate; }
  const float* first_moment() const { return m_.data(); }
  const float* second_moment() const { return v_.data(); }

 private:
  size_t n_;
  AdamOptions options_;
  int64_t step_ = 0;
  Matrix m_;
  Matrix v_;
};

}  // namespace metapg
