#include "metapg/graph/blend.h"

#include <gtest/gtest.h>

#include "metapg/graph/canonical.h"
#include "metapg/graph/equation_printer.h"
#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

TEST(BlendWeightTest, ParsesDyadicWeightsInLowestTerms) {
  EXPECT_EQ(ParseBlendWeight("0").numerator, 0);
  EXPECT_EQ(ParseBlendWeight("1").numerator, 1);
  EXPECT_EQ(ParseBlendWeight("1").log2_denominator, 0);
  const BlendWeight quarter = ParseBlendWeight("0.25");
  EXPECT_EQ(quarter.numerator, 1);
  EXPECT_EQ(quarter.log2_denominator, 2);
  const BlendWeight fine = ParseBlendWeight("0.6875");  // 11/16
  EXPECT_EQ(fine.numerator, 11);
  EXPECT_EQ(fine.log2_denominator, 4);
  EXPECT_EQ(ToString(fine), "0.6875");
  EXPECT_EQ(ToString(quarter), "0.25");
  EXPECT_EQ(ToString(ParseBlendWeight("1")), "1");
}

TEST(BlendWeightTest, RefusesWhatTheLanguageCannotScaleBy) {
  for (const char* bad : {"0.3", "1.5", "-0.25", "x", "", "0.25x", "nan"}) {
    try {
      ParseBlendWeight(bad);
      FAIL() << bad << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("multiple of 1/16"), std::string::npos) << e.what();
    }
  }
}

// B: the SAC graph with its losses scaled (policy x2, critic x0.1), so that a blend's losses
// are known multiples of SAC's.
Graph ScaledSac() {
  Graph g = SacGraph();
  std::vector<Node> nodes(g.nodes().begin(), g.nodes().end() - 2);
  const int policy = g.node(g.policy_loss_index()).inputs[0];
  const int critic = g.node(g.critic_loss_index()).inputs[0];
  nodes.push_back({Op::kScale2, {policy}});
  nodes.push_back({Op::kScale0p1, {critic}});
  const int n = static_cast<int>(nodes.size());
  nodes.push_back({Op::kPolicyLoss, {n - 2}});
  nodes.push_back({Op::kCriticLoss, {n - 1}});
  return Graph::FromNodes(std::move(nodes));
}

TEST(BlendGraphsTest, TheEndsAreTheTwoGraphs) {
  const Graph a = SacGraph(), b = ScaledSac();
  EXPECT_EQ(Canonicalize(BlendGraphs(a, b, ParseBlendWeight("1"))), Canonicalize(a));
  EXPECT_EQ(Canonicalize(BlendGraphs(a, b, ParseBlendWeight("0"))), Canonicalize(b));
}

TEST(BlendGraphsTest, AWeightIsHalvingsOfEachLossAddedUp) {
  const Graph a = SacGraph(), b = ScaledSac();
  const Graph blend = BlendGraphs(a, b, ParseBlendWeight("0.75"));  // 1/2 + 1/4 of A, 1/4 of B
  EXPECT_NO_THROW(Validate(blend));
  int halvings = 0;
  for (const Node& node : blend.nodes()) halvings += node.op == Op::kScale0p5;
  // per loss: A halved twice (1/2 and 1/4 share the first), B twice: 4, for two losses 8
  EXPECT_EQ(halvings, 8);
  const std::string equations = PrintEquations(blend);
  EXPECT_NE(equations.find("0.5"), std::string::npos) << equations;
}

TEST(BlendGraphsTest, SharesTheOptionalInputsEitherHolds) {
  const Graph a = SacGraph(), b = WarmStart("sac_done", 60, 1);
  const Graph blend = BlendGraphs(a, b, ParseBlendWeight("0.5"));
  EXPECT_TRUE(blend.inputs().done);
  EXPECT_FALSE(BlendGraphs(a, b, ParseBlendWeight("1")).inputs().done);  // pruned with B
}

TEST(BlendGraphsTest, RefusesAnInvalidGraph) {
  Graph broken = SacGraph();
  broken.mutable_nodes()[broken.policy_loss_index()].inputs[0] = 0;  // a network as a loss
  EXPECT_THROW(BlendGraphs(SacGraph(), broken, ParseBlendWeight("0.5")), GraphError);
}

}  // namespace
}  // namespace metapg
