#include "metapg/graph/graph.h"

#include <algorithm>

namespace metapg {

Graph Graph::WithInputs(const GraphInputs& inputs) {
  Graph graph;
  for (Op op : InputOps(inputs)) graph.nodes_.push_back({op, {}});
  graph.action_space_ = inputs.action_space;
  return graph;
}

int Graph::num_inputs() const {
  int n = 0;
  while (n < size() && Info(nodes_[n].op).role == OpRole::kInput) ++n;
  return n;
}

GraphInputs Graph::inputs() const {
  GraphInputs inputs;
  inputs.action_space = action_space_;
  int on_policy_held = 0;  // the on-policy inputs come as a set: all of them, or none
  for (int i = kNumInputs; i < num_inputs(); ++i) {
    if (nodes_[i].op == Op::kDone) inputs.done = true;
    if (Offers({.on_policy = true}, nodes_[i].op)) ++on_policy_held;
  }
  inputs.on_policy = on_policy_held == static_cast<int>(OnPolicyInputOps().size());
  return inputs;
}

int Graph::input_index(Op op) const {
  const int n = num_inputs();
  for (int i = 0; i < n; ++i) {
    if (nodes_[i].op == op) return i;
  }
  return -1;
}

int Graph::Add(Op op, std::vector<int> inputs) {
  nodes_.push_back({op, std::move(inputs)});
  return size() - 1;
}

void Graph::AddOutputs(int policy_loss_source, int critic_loss_source) {
  nodes_.push_back({Op::kPolicyLoss, {policy_loss_source}});
  nodes_.push_back({Op::kCriticLoss, {critic_loss_source}});
}

Graph Graph::FromNodes(std::vector<Node> nodes, ActionSpace action_space) {
  Graph graph;
  graph.nodes_ = std::move(nodes);
  graph.action_space_ = action_space;
  return graph;
}

std::string NodeLabel(const Graph& graph, int index) {
  return "node " + std::to_string(index) + " (" + std::string(Info(graph.node(index).op).name) +
         ")";
}

std::vector<ValueType> Validate(const Graph& graph) {
  const int n = graph.size();
  if (n < kNumInputs + kNumOutputs) {
    throw GraphError("graph has " + std::to_string(n) + " nodes; it needs the " +
                     std::to_string(kNumInputs) + " inputs and the 2 outputs");
  }
  std::vector<ValueType> types(n);
  const std::vector<Op>& optional = OptionalInputOps();
  int last_optional_rank = -1;  // of the optional input last seen, in OptionalInputOps order
  for (int i = 0; i < n; ++i) {
    const Node& node = graph.node(i);
    const OpInfo& info = Info(node.op);
    const std::string label = NodeLabel(graph, i);
    if (i < kNumInputs) {
      if (node.op != static_cast<Op>(i)) {
        throw GraphError(label + ": node " + std::to_string(i) + " must be the input '" +
                         std::string(Info(static_cast<Op>(i)).name) + "'");
      }
    } else if (i >= n - kNumOutputs) {
      const Op expected = i == n - 2 ? Op::kPolicyLoss : Op::kCriticLoss;
      if (node.op != expected) {
        throw GraphError(label +
                         ": the last two nodes must be the outputs policy_loss and "
                         "critic_loss; expected '" +
                         std::string(Info(expected).name) + "' here");
      }
    } else if (info.role == OpRole::kInput && Info(graph.node(i - 1).op).role == OpRole::kInput &&
               std::find(optional.begin(), optional.end(), node.op) != optional.end()) {
      const int rank =
          static_cast<int>(std::find(optional.begin(), optional.end(), node.op) - optional.begin());
      if (rank <= last_optional_rank) {
        std::string order;
        for (Op op : optional) order += (order.empty() ? "" : ", ") + std::string(Info(op).name);
        throw GraphError(label + ": each optional input appears at most once, right after the " +
                         "ten inputs, in the order " + order);
      }
      last_optional_rank = rank;
    } else if (std::find(optional.begin(), optional.end(), node.op) != optional.end()) {
      throw GraphError(label + ": an optional input comes right after the ten inputs, before " +
                       "any operation");
    } else if (info.role != OpRole::kOperation) {
      throw GraphError(label + ": " + (info.role == OpRole::kInput ? "an input" : "an output") +
                       " may not appear between the inputs and the outputs");
    }
    if (static_cast<int>(node.inputs.size()) != info.arity) {
      throw GraphError(label + ": takes " + std::to_string(info.arity) + " operands, got " +
                       std::to_string(node.inputs.size()));
    }
    std::vector<ValueType> operand_types;
    for (size_t slot = 0; slot < node.inputs.size(); ++slot) {
      const int from = node.inputs[slot];
      if (from < 0 || from >= i) {
        throw GraphError(label + ": operand " + std::to_string(slot) + " refers to node " +
                         std::to_string(from) + ", which is not an earlier node");
      }
      if (Info(graph.node(from).op).role == OpRole::kOutput) {
        throw GraphError(label + ": operand " + std::to_string(slot) + " refers to an output node");
      }
      operand_types.push_back(types[from]);
    }
    if (info.role == OpRole::kInput) {
      types[i] = InputType(node.op, graph.action_space());
      continue;
    }
    TypeCheck check = CheckTypes(node.op, operand_types);
    if (!check.type) throw GraphError(label + ": " + check.error);
    types[i] = *check.type;
  }
  return types;
}

std::vector<bool> ReachesOutput(const Graph& graph) {
  std::vector<bool> reached(graph.size(), false);
  for (int i = graph.size() - 1; i >= 0; --i) {
    const bool is_output = Info(graph.node(i).op).role == OpRole::kOutput;
    if (!is_output && !reached[i]) continue;
    reached[i] = true;
    for (int from : graph.node(i).inputs) reached[from] = true;
  }
  // the ten are the fixed layout every graph keeps; an optional input is there to be used.
  for (int i = 0; i < kNumInputs && i < graph.size(); ++i) reached[i] = true;
  return reached;
}

Graph Prune(const Graph& graph) {
  const std::vector<bool> keep = ReachesOutput(graph);
  std::vector<int> new_index(graph.size(), -1);
  std::vector<Node> nodes;
  for (int i = 0; i < graph.size(); ++i) {
    if (!keep[i]) continue;
    Node node = graph.node(i);
    for (int& from : node.inputs) from = new_index[from];
    new_index[i] = static_cast<int>(nodes.size());
    nodes.push_back(std::move(node));
  }
  return Graph::FromNodes(std::move(nodes), graph.action_space());
}

}  // namespace metapg
