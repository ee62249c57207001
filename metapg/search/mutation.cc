#include "metapg/search/mutation.h"

#include <algorithm>

#include "metapg/core/check.h"
#include "metapg/graph/offered_inputs.h"
#include "metapg/graph/random_node.h"

namespace metapg {
namespace {

int DrawNodeCount(const MutationOptions& options, Rng& rng) {
  double u = rng.Uniform();
  for (const auto& [count, p] : options.node_counts) {
    if (u < p) return count;
    u -= p;
  }
  return options.node_counts.back().first;
}

std::vector<int> ConsumerCounts(const Graph& g) {
  std::vector<int> uses(g.size(), 0);
  for (const Node& node : g.nodes()) {
    for (int from : node.inputs) ++uses[from];
  }
  return uses;
}

// Replaces `count` distinct operation nodes; false if a replacement could not be drawn.
bool NodeMutation(Graph& g, int count, Rng& rng) {
  const int first_op = g.num_inputs(), end_op = g.size() - kNumOutputs;
  std::vector<int> candidates;
  for (int i = first_op; i < end_op; ++i) candidates.push_back(i);
  count = std::min<int>(count, candidates.size());
  // a partial Fisher-Yates picks `count` distinct nodes
  for (int k = 0; k < count; ++k) {
    std::swap(candidates[k], candidates[k + rng.UniformInt(candidates.size() - k)]);
  }
  std::sort(candidates.begin(), candidates.begin() + count);
  for (int k = 0; k < count; ++k) {
    const int target = candidates[k];
    const std::vector<ValueType> types = Validate(g);
    const std::vector<int> uses = ConsumerCounts(g);
    RandomNodeOptions options;
    if (uses[target] > 0) options.required_type = types[target];
    std::vector<ValueType> earlier(types.begin(), types.begin() + target);
    std::optional<Node> node = RandomOpNode(earlier, rng, options);
    if (!node) return false;
    g.mutable_nodes()[target] = std::move(*node);
  }
  return true;
}

// Re-points one operand edge of an operation or output node to another earlier node that
// keeps the node valid with the same type; false if the drawn edge has no alternative.
bool EdgeMutation(Graph& g, Rng& rng) {
  const std::vector<ValueType> types = Validate(g);
  const int first_op = g.num_inputs();
  const int target = first_op + static_cast<int>(rng.UniformInt(g.size() - first_op));
  Node& node = g.mutable_nodes()[target];
  const int slot = static_cast<int>(rng.UniformInt(node.inputs.size()));
  std::vector<int> alternatives;
  std::vector<ValueType> operand_types;
  for (int from : node.inputs) operand_types.push_back(types[from]);
  for (int candidate = 0; candidate < target; ++candidate) {
    if (candidate == node.inputs[slot]) continue;
    if (Info(g.node(candidate).op).role == OpRole::kOutput) continue;
    operand_types[slot] = types[candidate];
    const TypeCheck check = CheckTypes(node.op, operand_types);
    if (check.type && *check.type == types[target]) alternatives.push_back(candidate);
  }
  if (alternatives.empty()) return false;
  node.inputs[slot] = alternatives[rng.UniformInt(alternatives.size())];
  return true;
}

}  // namespace

MutationResult Mutate(const Graph& given_parent, Rng& rng, const MutationOptions& options) {
  const Graph parent = WithOfferedInputs(given_parent, options.inputs);
  const bool node = rng.Uniform() < options.node_probability;
  const int count = node ? DrawNodeCount(options, rng) : 1;
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    Graph child = parent;
    const bool done = node ? NodeMutation(child, count, rng) : EdgeMutation(child, rng);
    if (!done) continue;
    try {
      Validate(child);
    } catch (const GraphError&) {
      continue;
    }
    return {std::move(child), node ? MutationKind::kNode : MutationKind::kEdge, count};
  }
  METAPG_CHECK(false) << "no valid child after " << options.max_attempts << " attempts";
  return {parent, MutationKind::kNode, 0};
}

}  // namespace metapg
