#include "metapg/report/graph_svg.h"

#include <gtest/gtest.h>

#include "metapg/core/error.h"
#include "metapg/graph/op.h"
#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(GraphSvgTest, TheWarmStartDiffersFromItselfNowhere) {
  const Graph sac = WarmStart("sac");
  for (bool marked : NodesNotIn(sac, sac)) EXPECT_FALSE(marked);
  EXPECT_EQ(Count(DrawGraphSvg(sac, sac), "#ffc966"), 0);
}

TEST(GraphSvgTest, MarksExactlyTheNodesThatComputeSomethingNew) {
  const Graph sac = WarmStart("sac");
  // SAC's inputs feeding a new expression: L_π = -(Q1(s, π(s))) and L_Q = |r_t|
  Graph graph = Graph::WithInputs();
  const int act = graph.Add(Op::kAbs, {static_cast<int>(Op::kReward)});
  const int neg = graph.Add(Op::kNeg, {act});
  graph.AddOutputs(neg, act);
  const std::vector<bool> marked = NodesNotIn(graph, sac);
  ASSERT_EQ(marked.size(), static_cast<size_t>(graph.size()));
  for (int i = 0; i < graph.size(); ++i) {
    EXPECT_EQ(marked[i], i == act || i == neg) << "node " << i;
  }
  // both new nodes are drawn filled; SAC itself draws no filled node
  EXPECT_EQ(Count(DrawGraphSvg(graph, sac), "fill=\"#ffc966\""), 2);
}

TEST(GraphSvgTest, RendersDotToAnInlineSvgElement) {
  const std::string svg = RenderDotSvg("digraph g { a -> b; b -> c; }");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u) << svg.substr(0, 80);
  EXPECT_EQ(Count(svg, "class=\"node\""), 3);
  EXPECT_EQ(Count(svg, "class=\"edge\""), 2);
  EXPECT_EQ(svg.find("<?xml"), std::string::npos);
}

TEST(GraphSvgTest, UnreadableDotIsAnInternalError) {
  EXPECT_THROW(RenderDotSvg("digraph { a -> "), InternalError);
}

}  // namespace
}  // namespace metapg
