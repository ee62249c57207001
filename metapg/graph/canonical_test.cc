#include "metapg/graph/canonical.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

// SAC with the operands of every commutative op reversed.
Graph CommutedSac() {
  Graph g = SacGraph();
  for (Node& node : g.mutable_nodes()) {
    if (Info(node.op).commutative) std::reverse(node.inputs.begin(), node.inputs.end());
  }
  return g;
}

// SAC with the policy-loss block moved after the critic-loss block (another valid order).
Graph ReorderedSac() {
  const Graph sac = SacGraph();
  // nodes 10..17 compute L_π, 18..34 L_Q; put 18..34 first, keeping 10 and 11 (which
  // 18..34 do not read) after them.
  std::vector<int> order;
  for (int i = 0; i < kNumInputs; ++i) order.push_back(i);
  for (int i = 18; i <= 34; ++i) order.push_back(i);
  for (int i = 10; i <= 17; ++i) order.push_back(i);
  order.push_back(35);
  order.push_back(36);
  std::vector<int> position(sac.size());
  for (int p = 0; p < sac.size(); ++p) position[order[p]] = p;
  std::vector<Node> nodes;
  for (int old_index : order) {
    Node node = sac.node(old_index);
    for (int& from : node.inputs) from = position[from];
    nodes.push_back(node);
  }
  return Graph::FromNodes(nodes);
}

TEST(CanonicalTest, FormOnlyChangesGiveTheSameCanonicalGraph) {
  const Graph canonical = Canonicalize(SacGraph());
  Validate(canonical);
  EXPECT_EQ(Canonicalize(CommutedSac()), canonical);
  const Graph reordered = ReorderedSac();
  Validate(reordered);
  EXPECT_EQ(Canonicalize(reordered), canonical);
  EXPECT_EQ(Canonicalize(PadGraph(SacGraph(), 60, 11)), canonical);
}

TEST(CanonicalTest, DuplicatedSubexpressionsAreMerged) {
  Graph g = SacGraph();
  // a second copy of Q1(s_t, a_t), placed before the critic errors, feeding the first one.
  Graph copy = Graph::WithInputs();
  for (int i = kNumInputs; i < 30; ++i) copy.Add(g.node(i).op, g.node(i).inputs);
  const int duplicate = copy.Add(Op::kQValue, {1, 5, 7});
  for (int i = 30; i < g.size() - kNumOutputs; ++i) {
    std::vector<int> inputs = g.node(i).inputs;
    for (int& from : inputs) from += from >= 30 ? 1 : 0;
    copy.Add(g.node(i).op, inputs);
  }
  copy.mutable_nodes()[31].inputs[1] = duplicate;
  copy.AddOutputs(17, 35);
  Validate(copy);
  EXPECT_EQ(Canonicalize(copy), Canonicalize(g));
}

TEST(CanonicalTest, DifferentFunctionsStayDifferent) {
  Graph g = SacGraph();
  g.mutable_nodes()[13].inputs[0] = static_cast<int>(Op::kQTarget1);
  EXPECT_NE(Canonicalize(g), Canonicalize(SacGraph()));
  EXPECT_NE(StructuralHashes(g)[17], StructuralHashes(SacGraph())[17]);
}

TEST(CanonicalTest, StructuralHashIgnoresCommutedOperandsOnly) {
  const std::vector<uint64_t> a = StructuralHashes(SacGraph());
  const std::vector<uint64_t> b = StructuralHashes(CommutedSac());
  EXPECT_EQ(a.back(), b.back());
  Graph swapped = SacGraph();
  std::swap(swapped.mutable_nodes()[16].inputs[0], swapped.mutable_nodes()[16].inputs[1]);
  EXPECT_NE(StructuralHashes(swapped)[16], a[16]);  // subtraction does not commute
}

}  // namespace
}  // namespace metapg
