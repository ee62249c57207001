#pragma once

// Which distribution a continuous policy network parameterizes. The paper's SAC (and ACME)
// use the tanh-squashed Gaussian (tanh_gaussian.h): the network outputs loc and a raw scale
// per action dimension. CleanRL's ppo_continuous_action.py (FACTS §10.D) uses a plain
// Gaussian (gaussian.h): the network outputs the mean alone and the log standard deviation is
// one learned parameter per action dimension, the same for every state. Discrete policies
// are categorical whatever this says.

namespace metapg {

enum class PolicyHead { kTanhGaussian, kGaussian };

// Parameters the head adds after the policy network's own in the policy's flat buffer: the
// Gaussian's state-independent log-std, one per action dimension.
inline int PolicyHeadParams(PolicyHead head, int action_dim) {
  return head == PolicyHead::kGaussian ? action_dim : 0;
}

inline const char* ToString(PolicyHead head) {
  return head == PolicyHead::kGaussian ? "gaussian" : "tanh_gaussian";
}

}  // namespace metapg
