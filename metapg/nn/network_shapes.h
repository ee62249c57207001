#pragma once

// What the policy and critic networks map, per action space: the one place the networks are
// adapted to the space (paper, App. A). Continuous (n = action dims): the policy outputs 2n
// (tanh-Gaussian loc and raw scale), a critic reads (state, action) and outputs 1. Discrete
// (n = number of actions): the policy outputs n logits, a critic reads the state and outputs
// one value per action.

#include "metapg/core/action_space.h"
#include "metapg/nn/mlp.h"

namespace metapg {

inline int PolicyOutputDim(ActionSpace space, int n) {
  return space == ActionSpace::kDiscrete ? n : 2 * n;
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

inline MlpShape PolicyShape(ActionSpace space, int obs, int n, const std::vector<int>& hidden) {
  return {obs, hidden, PolicyOutputDim(space, n)};
}
inline MlpShape CriticShape(ActionSpace space, int obs, int n, const std::vector<int>& hidden) {
  return {CriticInputDim(space, obs, n), hidden, CriticOutputDim(space, n)};
}

}  // namespace metapg
