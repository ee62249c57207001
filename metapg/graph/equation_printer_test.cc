#include "metapg/graph/equation_printer.h"

#include <gtest/gtest.h>

#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

TEST(EquationPrinterTest, SacReadsAsEquations8And9) {
  const std::string expected =
      "L_π = E[log π(ã_t|s_t) − min(Q1(s_t, ã_t), Q2(s_t, ã_t))]\n"
      "L_Q = E[(y1 − Q1(s_t, a_t))²] + E[(y1 − Q2(s_t, a_t))²]\n"
      "where ã_t ~ π(·|s_t)\n"
      "      ã_t+1 ~ π(·|s_t+1)\n"
      "      y1 = sg(r_t + γ·(min(Qtarg1(s_t+1, ã_t+1), Qtarg2(s_t+1, ã_t+1)) − "
      "log π(ã_t+1|s_t+1)))\n";
  EXPECT_EQ(PrintEquations(SacGraph()), expected);
  EXPECT_EQ(PrintEquations(WarmStart("sac", 60, 1)), expected);  // padding is not printed
}

TEST(EquationPrinterTest, ParenthesizesOnlyWhereNeeded) {
  Graph g = Graph::WithInputs();
  const int r = static_cast<int>(Op::kReward);
  const int gamma = static_cast<int>(Op::kDiscount);
  const int sum = g.Add(Op::kAdd2, {r, gamma});           // r_t + γ
  const int diff = g.Add(Op::kSub, {r, sum});             // r_t − (r_t + γ)
  const int product = g.Add(Op::kMul2, {sum, diff});      // (r_t + γ)·(r_t − (r_t + γ))
  const int negated = g.Add(Op::kNeg, {product});         // −((...)·(...))
  const int squared = g.Add(Op::kSquare, {r});            // r_t²
  const int ratio = g.Add(Op::kDiv, {squared, product});  // r_t² / ((...)·(...))
  EXPECT_EQ(PrintExpression(g, diff), "r_t − (r_t + γ)");
  EXPECT_EQ(PrintExpression(g, product), "(r_t + γ)·(r_t − (r_t + γ))");
  EXPECT_EQ(PrintExpression(g, negated), "−((r_t + γ)·(r_t − (r_t + γ)))");
  EXPECT_EQ(PrintExpression(g, ratio), "r_t² / ((r_t + γ)·(r_t − (r_t + γ)))");
  const int sum_minus = g.Add(Op::kSub, {sum, r});  // left operand of − needs none
  EXPECT_EQ(PrintExpression(g, sum_minus), "r_t + γ − r_t");
}

}  // namespace
}  // namespace metapg

namespace metapg {
namespace {

TEST(EquationPrinterTest, ALossPrintsInFullEvenWhenItsExpressionIsNamed) {
  const Graph sac = SacGraph();
  Graph g = Graph::WithInputs();
  for (int i = kNumInputs; i < sac.size() - kNumOutputs; ++i)
    g.Add(sac.node(i).op, sac.node(i).inputs);
  const int both = g.Add(Op::kAdd2, {34, 17});  // L_Q reads L_π's expression too
  g.AddOutputs(17, both);
  const std::string printed = PrintEquations(g);
  EXPECT_NE(printed.find("L_π = E[log π(ã_t|s_t) − min(Q1(s_t, ã_t), Q2(s_t, ã_t))]\n"),
            std::string::npos)
      << printed;
  EXPECT_NE(printed.find("y1 = E[log π(ã_t|s_t)"), std::string::npos) << printed;
}

}  // namespace
}  // namespace metapg
