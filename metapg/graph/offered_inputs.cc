#include "metapg/graph/offered_inputs.h"

#include "metapg/core/check.h"

namespace metapg {

void CheckInputsOffered(const Graph& graph, const GraphInputs& offered, std::string_view source,
                        std::string_view task) {
  if (graph.action_space() != offered.action_space) {
    throw GraphError(std::string(source) + ": the graph is typed for " +
                     std::string(ToString(graph.action_space())) + " actions; the task " +
                     std::string(task) + " has " + std::string(ToString(offered.action_space)) +
                     " actions");
  }
  const std::vector<bool> used = ReachesOutput(graph);
  for (int i = kNumInputs; i < graph.num_inputs(); ++i) {
    if (!used[i] || Offers(offered, graph.node(i).op)) continue;
    const bool on_policy_input = Offers({.on_policy = true}, graph.node(i).op);
    throw GraphError(
        std::string(source) + ": " + NodeLabel(graph, i) + ": the task " + std::string(task) +
        " does not offer this input; it offers " + ToString(offered) +
        (on_policy_input ? " (the on-policy inputs need train.family=on_policy)" : ""));
  }
}

Graph WithOfferedInputs(const Graph& graph, const GraphInputs& offered) {
  if (graph.inputs() == offered) return graph;
  METAPG_CHECK(graph.action_space() == offered.action_space)
      << "a graph for " << ToString(graph.action_space()) << " actions fitted to a task with "
      << ToString(offered.action_space) << " ones";
  const std::vector<Op> ops = InputOps(offered);
  const int old_inputs = graph.num_inputs(), new_inputs = static_cast<int>(ops.size());
  std::vector<int> new_index(graph.size(), -1);
  std::vector<Node> nodes;
  for (int k = 0; k < new_inputs; ++k) nodes.push_back({ops[k], {}});
  for (int i = 0; i < old_inputs; ++i) {
    const Op op = graph.node(i).op;
    for (int k = 0; k < new_inputs; ++k) {
      if (ops[k] == op) new_index[i] = k;
    }
    if (new_index[i] >= 0) continue;
    // a dropped input: only dead nodes read it (the caller checked), so any input of its
    // type keeps them valid.
    for (int k = 0; k < new_inputs && new_index[i] < 0; ++k) {
      if (Info(ops[k]).input_type == Info(op).input_type) new_index[i] = k;
    }
    METAPG_CHECK(new_index[i] >= 0) << "no input of the type of " << Info(op).name;
  }
  const std::vector<bool> used = ReachesOutput(graph);
  for (int i = old_inputs; i < graph.size(); ++i) {
    Node node = graph.node(i);
    for (int& from : node.inputs) {
      METAPG_CHECK(from < kNumInputs || from >= old_inputs ||
                   Offers(offered, graph.node(from).op) || !used[i])
          << NodeLabel(graph, i) << " uses an input the task does not offer";
      from = new_index[from];
    }
    new_index[i] = i - old_inputs + new_inputs;
    nodes.push_back(std::move(node));
  }
  return Graph::FromNodes(std::move(nodes), graph.action_space());
}

}  // namespace metapg
