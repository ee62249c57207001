#include "metapg/graph/graph.h"

#include <gtest/gtest.h>

#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

void ExpectGraphError(const Graph& graph, const std::string& fragment) {
  try {
    Validate(graph);
    FAIL() << "expected a GraphError containing '" << fragment << "'";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(GraphTest, SacValidatesWithTheExpectedTypes) {
  const Graph sac = SacGraph();
  const std::vector<ValueType> types = Validate(sac);
  EXPECT_EQ(types[10], ValueType::Distribution());
  EXPECT_EQ(types[11], ValueType::Tensor(Shape::kBatchAction));
  EXPECT_EQ(types[sac.policy_loss_index()], ValueType::Tensor(Shape::kScalar));
}

TEST(GraphTest, RejectsAnEdgeToALaterNode) {
  Graph g = SacGraph();
  g.mutable_nodes()[12].inputs[0] = 20;
  ExpectGraphError(g, "node 12 (log_prob): operand 0 refers to node 20, which is not an earlier");
}

TEST(GraphTest, RejectsASelfLoop) {
  Graph g = SacGraph();
  g.mutable_nodes()[15].inputs[1] = 15;
  ExpectGraphError(g, "node 15");
}

TEST(GraphTest, RejectsWrongArityAndTypeMismatch) {
  Graph g = SacGraph();
  g.mutable_nodes()[16].inputs.push_back(3);
  ExpectGraphError(g, "node 16 (sub): takes 2 operands, got 3");
  g = SacGraph();
  g.mutable_nodes()[13].inputs = {2, 5, 6};  // q_value(q2, s_t, s_t+1)
  ExpectGraphError(g, "node 13 (q_value): operand 2 is [batch, state], expected [batch, action]");
}

TEST(GraphTest, RejectsMissingOrMisplacedOutputs) {
  Graph g = SacGraph();
  g.mutable_nodes().pop_back();
  ExpectGraphError(g, "outputs");
  g = SacGraph();
  g.mutable_nodes()[3].op = Op::kQ1;
  ExpectGraphError(g, "node 3 (q1): node 3 must be the input 'qtarg1'");
}

TEST(GraphTest, RejectsANonScalarLoss) {
  Graph g = SacGraph();
  g.mutable_nodes()[g.policy_loss_index()].inputs[0] = 16;  // the un-averaged policy term
  ExpectGraphError(g, "(policy_loss): operand 0 is [batch], expected a scalar");
}

TEST(GraphTest, PruneDropsOnlyDeadNodes) {
  const Graph sac = SacGraph();
  const Graph padded = PadGraph(sac, 60, /*seed=*/3);
  EXPECT_EQ(padded.size(), 60);
  EXPECT_EQ(Prune(padded), sac);
  EXPECT_EQ(Prune(sac), sac);
}

}  // namespace
}  // namespace metapg
