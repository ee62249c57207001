#include "metapg/graph/canonical.h"

#include <algorithm>
#include <map>
#include <queue>

#include "metapg/core/rng.h"

namespace metapg {
namespace {

uint64_t HashNode(Op op, std::vector<uint64_t> operand_hashes, bool commutative) {
  if (commutative) std::sort(operand_hashes.begin(), operand_hashes.end());
  uint64_t h = Mix64(0x5bd1e995ULL + static_cast<uint64_t>(op));
  for (uint64_t operand : operand_hashes) h = Mix64(h ^ operand) + 0x9e3779b97f4a7c15ULL;
  return h;
}

}  // namespace

std::vector<uint64_t> StructuralHashes(const Graph& graph) {
  std::vector<uint64_t> hashes(graph.size());
  for (int i = 0; i < graph.size(); ++i) {
    const Node& node = graph.node(i);
    std::vector<uint64_t> operands;
    for (int from : node.inputs) operands.push_back(hashes[from]);
    hashes[i] = HashNode(node.op, std::move(operands), Info(node.op).commutative);
  }
  return hashes;
}

Graph Canonicalize(const Graph& input) {
  const Graph graph = Prune(input);
  const std::vector<uint64_t> hashes = StructuralHashes(graph);
  const int n = graph.size();
  const int first_output = n - kNumOutputs;
  const int num_inputs = graph.num_inputs();

  // merge nodes that compute the same expression: keep the first of each hash.
  std::vector<int> representative(n);
  std::map<uint64_t, int> first_with_hash;
  for (int i = 0; i < n; ++i) {
    representative[i] = i;
    if (i >= num_inputs && i < first_output) {
      auto [it, inserted] = first_with_hash.emplace(hashes[i], i);
      if (!inserted) representative[i] = it->second;
    }
  }
  auto operands_of = [&](int i) {
    std::vector<int> operands;
    for (int from : graph.node(i).inputs) operands.push_back(representative[from]);
    if (Info(graph.node(i).op).commutative) {
      std::stable_sort(operands.begin(), operands.end(),
                       [&](int a, int b) { return hashes[a] < hashes[b]; });
    }
    return operands;
  };

  // kahn's algorithm over the distinct op nodes, ready nodes taken by structural hash.
  std::vector<int> pending(n, 0);
  std::vector<std::vector<int>> consumers(n);
  std::vector<bool> is_distinct_op(n, false);
  for (int i = num_inputs; i < first_output; ++i) {
    if (representative[i] != i) continue;
    is_distinct_op[i] = true;
    for (int from : operands_of(i)) {
      if (from >= num_inputs) {
        ++pending[i];
        consumers[from].push_back(i);
      }
    }
  }
  using Ready = std::pair<uint64_t, int>;
  std::priority_queue<Ready, std::vector<Ready>, std::greater<>> ready;
  for (int i = num_inputs; i < first_output; ++i) {
    if (is_distinct_op[i] && pending[i] == 0) ready.push({hashes[i], i});
  }
  std::vector<int> new_index(n, -1);
  for (int i = 0; i < num_inputs; ++i) new_index[i] = i;
  std::vector<Node> nodes(graph.nodes().begin(), graph.nodes().begin() + num_inputs);
  while (!ready.empty()) {
    const int i = ready.top().second;
    ready.pop();
    Node node{graph.node(i).op, operands_of(i)};
    for (int& from : node.inputs) from = new_index[from];
    new_index[i] = static_cast<int>(nodes.size());
    nodes.push_back(std::move(node));
    for (int consumer : consumers[i]) {
      if (--pending[consumer] == 0) ready.push({hashes[consumer], consumer});
    }
  }
  for (int i = first_output; i < n; ++i) {
    Node node{graph.node(i).op, operands_of(i)};
    for (int& from : node.inputs) from = new_index[from];
    nodes.push_back(std::move(node));
  }
  return Graph::FromNodes(std::move(nodes), graph.action_space());
}

}  // namespace metapg
