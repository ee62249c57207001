#pragma once

// The kind of action a task takes, shared by the environments (how the action buffer is
// read), the networks (what the policy and critics output) and the graph language (which
// value types the action inputs have).

#include <string_view>

namespace metapg {

enum class ActionSpace {
  // action_dim floats per instance in [-1, 1], mapped to the actuator range.
  kContinuous,
  // one float per instance (action_dim is 1) holding the action index 0..num_actions-1.
  kDiscrete,
};

// "continuous" or "discrete".
constexpr std::string_view ToString(ActionSpace space) {
  return space == ActionSpace::kDiscrete ? "discrete" : "continuous";
}

}  // namespace metapg
