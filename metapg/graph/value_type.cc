#include "metapg/graph/value_type.h"

namespace metapg {

std::string ToString(ValueType type) {
  switch (type.kind) {
    case ValueKind::kDistribution:
      return "distribution";
    case ValueKind::kPolicyNetwork:
      return "policy network";
    case ValueKind::kCriticNetwork:
      return "critic network";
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
  }
  return "?";
}

}  // namespace metapg
