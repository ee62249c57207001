#pragma once

// A loss graph: one DAG holding both the policy loss and the critic loss (paper §3.2,
// App. A). Nodes are stored in topological order: the ten inputs first, in the fixed order
// of op.h, then the optional inputs the graph may use (graph_inputs.h; none for the paper's
// tasks), then operation nodes, each reading only earlier nodes, then the two outputs
// (L_π, then L_Q), each reading one earlier node.

#include <string>
#include <vector>

#include "metapg/core/error.h"
#include "metapg/graph/graph_inputs.h"
#include "metapg/graph/op.h"
#include "metapg/graph/value_type.h"

namespace metapg {

struct Node {
  Op op = Op::kPolicy;
  std::vector<int> inputs;  // indices of earlier nodes, one per operand
  bool operator==(const Node&) const = default;
};

// A graph that breaks the rules above; the message names the node and what was expected.
class GraphError : public InputError {
 public:
  explicit GraphError(const std::string& message) : InputError(message) {}
};

class Graph {
 public:
  // A graph holding only the inputs (the ten, then the optional ones `inputs` offers), typed
  // for inputs.action_space; add operations, then outputs.
  static Graph WithInputs(const GraphInputs& inputs = {});

  // Appends an operation node and returns its index. Does not validate.
  int Add(Op op, std::vector<int> inputs);
  // Appends the two output nodes.
  void AddOutputs(int policy_loss_source, int critic_loss_source);

  const std::vector<Node>& nodes() const { return nodes_; }
  std::vector<Node>& mutable_nodes() { return nodes_; }
  const Node& node(int index) const { return nodes_[index]; }
  int size() const { return static_cast<int>(nodes_.size()); }
  // The number of input nodes at the start: 10, plus the optional inputs the graph holds.
  int num_inputs() const;
  // The optional inputs the graph holds, and its action space.
  GraphInputs inputs() const;
  // The space the graph is typed for: it types the networks and a_t (InputType in op.h).
  ActionSpace action_space() const { return action_space_; }
  // The index of input node `op`, or -1 when the graph does not hold it.
  int input_index(Op op) const;
  int policy_loss_index() const { return size() - 2; }
  int critic_loss_index() const { return size() - 1; }
  bool operator==(const Graph&) const = default;

  // Builds a graph from raw nodes (e.g. a file); call Validate to check it.
  static Graph FromNodes(std::vector<Node> nodes,
                         ActionSpace action_space = ActionSpace::kContinuous);

 private:
  std::vector<Node> nodes_;
  ActionSpace action_space_ = ActionSpace::kContinuous;
};

// "node 12 (sub)": how errors and printers refer to a node.
std::string NodeLabel(const Graph& graph, int index);

// Checks the layout (the ten inputs first in order, then optional inputs in their order, each
// at most once, outputs last, edges to earlier nodes only, arity) and every op's type rule, with
// the inputs typed for graph.action_space(). Returns
// the type of every node; throws GraphError on the first violation.
std::vector<ValueType> Validate(const Graph& graph);

// The nodes that contribute to an output (the ten inputs always count as reached; an
// optional input only when a reached node reads it).
std::vector<bool> ReachesOutput(const Graph& graph);

// Drops every operation node, and every optional input, that does not contribute to an
// output; keeps node order.
Graph Prune(const Graph& graph);

}  // namespace metapg
