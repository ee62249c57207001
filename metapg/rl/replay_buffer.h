#pragma once

// Uniform experience replay: a ring of transitions (s, a, r, s', done) in flat row-major
// arrays, allocated once; done is 1 where s' is terminal (never for a truncation). Sampling
// writes a minibatch into caller-owned arrays; neither Add nor Sample allocates.

#include <cstddef>
#include <vector>

#include "metapg/core/rng.h"

namespace metapg {

class ReplayBuffer {
 public:
  ReplayBuffer(int capacity, int obs_dim, int action_dim);

  void Add(const float* state, const float* action, float reward, const float* next_state,
           bool done = false);

  // `batch` transitions drawn uniformly with replacement; requires size() > 0. `dones`, when
  // given, receives 1.0f or 0.0f per row; the draws do not depend on whether it is given.
  void Sample(int batch, Rng& rng, float* states, float* actions, float* rewards,
              float* next_states, float* dones = nullptr) const;

  int size() const { return size_; }
  int capacity() const { return capacity_; }

 private:
  int capacity_, obs_dim_, action_dim_;
  int size_ = 0;
  int next_ = 0;
  std::vector<float> states_, actions_, rewards_, next_states_, dones_;
};

}  // namespace metapg
