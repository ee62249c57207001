#include "metapg/graph/random_node.h"

#include <vector>

namespace metapg {

std::optional<Node> RandomOpNode(std::span<const ValueType> earlier_types, Rng& rng,
                                 const RandomNodeOptions& options) {
  // a graph's space shows in its network and action types (value_type.h)
  ActionSpace space = ActionSpace::kContinuous;
  bool on_policy = false;  // an on-policy graph holds v
  for (const ValueType& type : earlier_types) {
    if (type.action_space() == ActionSpace::kDiscrete) space = ActionSpace::kDiscrete;
    if (type.kind == ValueKind::kValueNetwork) on_policy = true;
  }
  const std::vector<Op>& ops = OperationOps(space, on_policy);
  std::vector<int> candidates;
  std::vector<ValueType> operand_types;
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    const Op op = ops[rng.UniformInt(ops.size())];
    const OpInfo& info = Info(op);
    Node node{op, {}};
    operand_types.clear();
    bool feasible = true;
    for (int slot = 0; slot < info.arity && feasible; ++slot) {
      candidates.clear();
      for (int i = 0; i < static_cast<int>(earlier_types.size()); ++i) {
        if (SlotAccepts(op, slot, earlier_types[i])) candidates.push_back(i);
      }
      if (candidates.empty()) {
        feasible = false;
        break;
      }
      const int pick = candidates[rng.UniformInt(candidates.size())];
      node.inputs.push_back(pick);
      operand_types.push_back(earlier_types[pick]);
    }
    if (!feasible) continue;
    TypeCheck check = CheckTypes(op, operand_types);
    if (!check.type) continue;
    if (options.required_type && *check.type != *options.required_type) continue;
    return node;
  }
  return std::nullopt;
}

}  // namespace metapg
