#pragma once

// The types that flow along a loss graph's edges. Tensors carry a shape class rather than
// concrete sizes: the same graph runs on any batch and any observation or action size.
//
// The action space (core/action_space.h) is part of the types of the networks, the
// distributions and the actions, so the type rules alone keep a graph in one space: a
// continuous graph's values never meet a discrete graph's. The continuous types are exactly
// the paper's (space = kContinuous is their default).

#include <string>

#include "metapg/core/action_space.h"

namespace metapg {

enum class ValueKind {
  kTensor,
  kDistribution,
  kPolicyNetwork,
  kCriticNetwork,
  // one discrete action index per row ([batch]); not a tensor, so no arithmetic takes it
  kActionIndex,
  // the on-policy trainer's state-value network v(s) (graph_inputs.h), appended
  kValueNetwork,
};

// Shape classes of tensors: scalar, [batch], [batch, action] (a continuous action vector),
// [batch, state], and [batch, actions] (discrete: one value per action, e.g. log π(·|s) or
// Q(s, ·)).
enum class Shape { kScalar, kBatch, kBatchAction, kBatchState, kBatchActions };

struct ValueType {
  ValueKind kind = ValueKind::kTensor;
  Shape shape = Shape::kScalar;  // meaningful for tensors only
  // meaningful for networks, distributions and actions only
  ActionSpace space = ActionSpace::kContinuous;

  static ValueType Tensor(Shape shape) { return {ValueKind::kTensor, shape}; }
  static ValueType Distribution(ActionSpace space = ActionSpace::kContinuous) {
    return {ValueKind::kDistribution, Shape::kBatchAction, space};
  }
  static ValueType PolicyNetwork(ActionSpace space = ActionSpace::kContinuous) {
    return {ValueKind::kPolicyNetwork, Shape::kScalar, space};
  }
  static ValueType CriticNetwork(ActionSpace space = ActionSpace::kContinuous) {
    return {ValueKind::kCriticNetwork, Shape::kScalar, space};
  }
  static ValueType ValueNetwork() { return {ValueKind::kValueNetwork, Shape::kScalar}; }
  // An action of the space: a [batch, action] tensor, or a discrete action index.
  static ValueType Action(ActionSpace space) {
    if (space == ActionSpace::kDiscrete) {
      return {ValueKind::kActionIndex, Shape::kBatch, ActionSpace::kDiscrete};
    }
    return Tensor(Shape::kBatchAction);
  }

  bool is_tensor() const { return kind == ValueKind::kTensor; }
  bool is_array() const { return is_tensor() && shape != Shape::kScalar; }
  bool is_scalar() const { return is_tensor() && shape == Shape::kScalar; }
  bool is_action() const {
    return kind == ValueKind::kActionIndex || (is_tensor() && shape == Shape::kBatchAction);
  }
  // The space of an action, distribution or network (continuous for a [batch, action] tensor).
  ActionSpace action_space() const { return is_tensor() ? ActionSpace::kContinuous : space; }
  bool operator==(const ValueType&) const = default;
};

// "scalar", "[batch]", "[batch, action]", "[batch, actions]", "distribution", "categorical
// distribution", "policy network", "discrete action", ...
std::string ToString(ValueType type);

}  // namespace metapg
