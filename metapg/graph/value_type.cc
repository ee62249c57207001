#include "metapg/graph/value_type.h"

namespace metapg {

std::string ToString(ValueType type) {
  const bool discrete = type.space == ActionSpace::kDiscrete;
  switch (type.kind) {
    case ValueKind::kDistribution:
      return discrete ? "categorical distribution" : "distribution";
    case ValueKind::kPolicyNetwork:
      return discrete ? "categorical policy network" : "policy network";
    case ValueKind::kCriticNetwork:
      return discrete ? "critic network (a value per action)" : "critic network";
    case ValueKind::kActionIndex:
      return "discrete action";
    case ValueKind::kValueNetwork:
      return "state-value network";
    case ValueKind::kTensor:
      break;
  }
  switch (type.shape) {
    case Shape::kScalar:
      return "scalar";
    case Shape::kBatch:
      return "[batch]";
    case Shape::kBatchAction:
      return "[batch, action]";
    case Shape::kBatchState:
      return "[batch, state]";
    case Shape::kBatchActions:
      return "[batch, actions]";
  }
  return "?";
}

}  // namespace metapg
