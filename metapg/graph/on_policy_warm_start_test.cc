#include "metapg/graph/on_policy_warm_start.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "metapg/graph/dot_printer.h"
#include "metapg/graph/equation_printer.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/offered_inputs.h"
#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

bool Contains(const std::vector<Op>& ops, Op op) {
  return std::find(ops.begin(), ops.end(), op) != ops.end();
}

TEST(OnPolicyInputsTest, ComeAfterDoneInTheirFixedOrder) {
  const std::vector<Op> ops = InputOps({.done = true, .on_policy = true});
  ASSERT_EQ(ops.size(), 17u);
  EXPECT_EQ(ops[10], Op::kDone);
  const std::vector<Op> expected = {Op::kValueNet,  Op::kLogProbOld, Op::kValueOld,
                                    Op::kAdvantage, Op::kReturn,     Op::kClipEpsilon};
  EXPECT_EQ(std::vector<Op>(ops.begin() + 11, ops.end()), expected);
  EXPECT_EQ(InputOps({.on_policy = true}).size(), 16u);
  EXPECT_EQ(Info(Op::kValueNet).input_type, ValueType::ValueNetwork());
  EXPECT_EQ(Info(Op::kClipEpsilon).input_type, ValueType::Tensor(Shape::kScalar));
  // the paper's inputs and op codes do not move
  EXPECT_EQ(static_cast<int>(Op::kDone), 52);
  EXPECT_EQ(InputOps({}).size(), 10u);
}

TEST(OnPolicyInputsTest, OnlyOnPolicyGraphsDrawTheOnPolicyOps) {
  for (ActionSpace space : {ActionSpace::kContinuous, ActionSpace::kDiscrete}) {
    const std::vector<Op>& off = OperationOps(space);
    const std::vector<Op>& on = OperationOps(space, /*on_policy=*/true);
    EXPECT_EQ(on.size(), off.size() + 3);
    for (Op op : {Op::kStateValue, Op::kClipRatio, Op::kClipEpsilonRange}) {
      EXPECT_FALSE(Contains(off, op));
      EXPECT_TRUE(Contains(on, op));
    }
    EXPECT_TRUE(std::equal(off.begin(), off.end(), on.begin()));  // appended
  }
}

TEST(OnPolicyInputsTest, TypeRulesOfTheNewOps) {
  const ValueType batch = ValueType::Tensor(Shape::kBatch);
  const ValueType scalar = ValueType::Tensor(Shape::kScalar);
  const ValueType state = ValueType::Tensor(Shape::kBatchState);
  const ValueType value_types[] = {ValueType::ValueNetwork(), state};
  EXPECT_EQ(CheckTypes(Op::kStateValue, value_types).type, batch);
  const ValueType critic_types[] = {ValueType::CriticNetwork(), state};
  EXPECT_NE(CheckTypes(Op::kStateValue, critic_types).error.find("state-value network"),
            std::string::npos);
  const ValueType clip_types[] = {batch, scalar};
  EXPECT_EQ(CheckTypes(Op::kClipRatio, clip_types).type, batch);
  const ValueType bad_clip[] = {batch, batch};
  EXPECT_NE(CheckTypes(Op::kClipEpsilonRange, bad_clip).error.find("operand 1"), std::string::npos);
}

TEST(OnPolicyWarmStartTest, ValidTypedAndPrinted) {
  for (const Graph& g : {PpoGraph(), PpoContinuousGraph(), A2cGraph()}) {
    Validate(g);
    EXPECT_TRUE(g.inputs().on_policy);
    EXPECT_FALSE(g.inputs().done);
    EXPECT_EQ(GraphFromJson(GraphToJson(g), "ppo.json"), g);
    EXPECT_NE(PrintDot(g).find("state_value"), std::string::npos);
  }
  EXPECT_EQ(Prune(PpoGraph()), PpoGraph()) << "every node and input contributes";
  EXPECT_EQ(Prune(PpoContinuousGraph()), PpoContinuousGraph());
  EXPECT_EQ(PpoGraph().action_space(), ActionSpace::kDiscrete);
  EXPECT_EQ(PpoContinuousGraph().action_space(), ActionSpace::kContinuous);
  const std::string ppo = PrintEquations(PpoGraph());
  EXPECT_NE(ppo.find("clip(y1, 1 ± ε)"), std::string::npos) << ppo;
  EXPECT_NE(ppo.find("V_old + clip(V(s_t) − V_old, ±ε)"), std::string::npos) << ppo;
  EXPECT_NE(ppo.find("exp(log π(a_t|s_t) − logπ_old)"), std::string::npos) << ppo;
  EXPECT_LE(PpoGraph().size(), kDefaultMaxGraphSize);
  EXPECT_EQ(WarmStart("ppo").size(), kDefaultMaxGraphSize);
  EXPECT_TRUE(IsWarmStartName("a2c"));
}

TEST(OnPolicyWarmStartTest, FitsACartPoleRolloutAndIsRefusedOffPolicy) {
  const GraphInputs on_policy{
      .done = true, .on_policy = true, .action_space = ActionSpace::kDiscrete};
  const Graph fitted = WithOfferedInputs(PpoGraph(), on_policy);
  EXPECT_EQ(fitted.input_index(Op::kDone), 10);
  EXPECT_EQ(fitted.input_index(Op::kValueNet), 11);
  EXPECT_EQ(fitted.size(), PpoGraph().size() + 1);
  EXPECT_EQ(PrintEquations(fitted), PrintEquations(PpoGraph()));
  CheckInputsOffered(fitted, on_policy, "ppo", "cartpole_v1");
  const GraphInputs off_policy{.done = true, .action_space = ActionSpace::kDiscrete};
  try {
    CheckInputsOffered(PpoGraph(), off_policy, "ppo", "cartpole_v1");
    FAIL() << "an off-policy task offered v";
  } catch (const GraphError& e) {
    EXPECT_EQ(std::string(e.what()),
              "ppo: node 10 (v): the task cartpole_v1 does not offer this input; it offers the "
              "paper's ten inputs and done_t (the on-policy inputs need train.family=on_policy)");
  }
  // a graph holding only some on-policy inputs (pruned) is fitted to the whole set
  Graph partial = Prune(A2cGraph());
  EXPECT_LT(partial.num_inputs(), 16);
  EXPECT_FALSE(partial.inputs().on_policy);
  const Graph refitted = WithOfferedInputs(partial, on_policy);
  EXPECT_EQ(refitted.num_inputs(), 17);
  EXPECT_EQ(PrintEquations(refitted), PrintEquations(A2cGraph()));
}

}  // namespace
}  // namespace metapg
