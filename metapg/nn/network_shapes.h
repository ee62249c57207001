#pragma once

// What the policy and critic networks map, per action space: the one place the networks are
// adapted to the space (paper, App. A). Continuous (n = action dims): the policy outputs 2n
// (tanh-Gaussian loc and raw scale), a critic reads (state, action) and outputs 1. Discrete
// (n = number of actions): the policy outputs n logits, a critic reads the state and outputs
// one value per action. A continuous policy with the Gaussian head (policy_head.h) outputs the
// mean alone, n; its log-std lives beside the network's parameters.

#include "metapg/core/action_space.h"
#include "metapg/nn/mlp.h"
#include "metapg/nn/policy_head.h"

namespace metapg {

inline int PolicyOutputDim(ActionSpace space, int n, PolicyHead head = PolicyHead::kTanhGaussian) {
  if (space == ActionSpace::kDiscrete || head == PolicyHead::kGaussian) return n;
  return 2 * n;
}
// Floats the policy's flat buffer holds beyond the network's parameters.
inline int PolicyExtraParams(ActionSpace space, int n, PolicyHead head) {
  return space == ActionSpace::kDiscrete ? 0 : PolicyHeadParams(head, n);
}
inline int CriticInputDim(ActionSpace space, int obs, int n) {
  return space == ActionSpace::kDiscrete ? obs : obs + n;
}
inline int CriticOutputDim(ActionSpace space, int n) {
  return space == ActionSpace::kDiscrete ? n : 1;
}
// Floats per row of an action buffer: the action vector, or one index.
inline int ActionFloats(ActionSpace space, int n) {
  return space == ActionSpace::kDiscrete ? 1 : n;
}

inline MlpShape PolicyShape(ActionSpace space, int obs, int n, const std::vector<int>& hidden,
                            PolicyHead head = PolicyHead::kTanhGaussian) {
  return {obs, hidden, PolicyOutputDim(space, n, head)};
}
inline MlpShape CriticShape(ActionSpace space, int obs, int n, const std::vector<int>& hidden) {
  return {CriticInputDim(space, obs, n), hidden, CriticOutputDim(space, n)};
}

}  // namespace metapg
