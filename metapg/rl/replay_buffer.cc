#include "metapg/rl/replay_buffer.h"

#include <cstring>

#include "metapg/core/check.h"

namespace metapg {

ReplayBuffer::ReplayBuffer(int capacity, int obs_dim, int action_dim)
    : capacity_(capacity),
      obs_dim_(obs_dim),
      action_dim_(action_dim),
      states_(static_cast<size_t>(capacity) * obs_dim),
      actions_(static_cast<size_t>(capacity) * action_dim),
      rewards_(capacity),
      next_states_(static_cast<size_t>(capacity) * obs_dim),
      dones_(capacity) {
  METAPG_CHECK(capacity > 0) << "replay capacity " << capacity;
}

void ReplayBuffer::Add(const float* state, const float* action, float reward,
                       const float* next_state, bool done) {
  const size_t i = next_;
  std::memcpy(&states_[i * obs_dim_], state, obs_dim_ * sizeof(float));
  std::memcpy(&actions_[i * action_dim_], action, action_dim_ * sizeof(float));
  rewards_[i] = reward;
  std::memcpy(&next_states_[i * obs_dim_], next_state, obs_dim_ * sizeof(float));
  dones_[i] = done ? 1.0f : 0.0f;
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

void ReplayBuffer::Sample(int batch, Rng& rng, float* states, float* actions, float* rewards,
                          float* next_states, float* dones) const {
  METAPG_CHECK(size_ > 0) << "sampling an empty replay buffer";
  for (int b = 0; b < batch; ++b) {
    const size_t i = rng.UniformInt(size_);
    std::memcpy(states + b * obs_dim_, &states_[i * obs_dim_], obs_dim_ * sizeof(float));
    std::memcpy(actions + b * action_dim_, &actions_[i * action_dim_], action_dim_ * sizeof(float));
    rewards[b] = rewards_[i];
    std::memcpy(next_states + b * obs_dim_, &next_states_[i * obs_dim_], obs_dim_ * sizeof(float));
    if (dones != nullptr) dones[b] = dones_[i];
  }
}

}  // namespace metapg
