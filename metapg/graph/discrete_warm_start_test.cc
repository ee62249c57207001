#include "metapg/graph/discrete_warm_start.h"

#include <gtest/gtest.h>

#include "metapg/graph/equation_printer.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/offered_inputs.h"
#include "metapg/graph/random_node.h"
#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

const GraphInputs kCartpole = {.done = true, .action_space = ActionSpace::kDiscrete};

TEST(DiscreteWarmStartTest, EachIsAValidDiscreteGraphThatReadsDone) {
  for (const char* name : {"sac_discrete", "dqn", "dqn_clipped", "dqn_reg"}) {
    const Graph g = WarmStart(name, 1);
    EXPECT_EQ(g.action_space(), ActionSpace::kDiscrete) << name;
    const std::vector<ValueType> types = Validate(g);
    EXPECT_EQ(types[static_cast<int>(Op::kAction)], ValueType::Action(ActionSpace::kDiscrete));
    EXPECT_EQ(types[static_cast<int>(Op::kPolicy)].space, ActionSpace::kDiscrete);
    EXPECT_TRUE(ReachesOutput(g)[g.input_index(Op::kDone)]) << name;
    EXPECT_NO_THROW(CheckInputsOffered(g, kCartpole, name, "cartpole_v1"));
    EXPECT_EQ(Prune(WarmStart(name, 60, 5)), g) << name << ": padding reaches no output";
  }
}

TEST(DiscreteWarmStartTest, EquationsAreTheExactExpectations) {
  EXPECT_EQ(PrintEquations(DiscreteSacGraph()),
            "L_π = E[sum_last(π(·|s_t)·(log π(·|s_t) − min(Q1(s_t, ·), Q2(s_t, ·))))]\n"
            "L_Q = E[(y2 − Q1(s_t, a_t))²] + E[(y2 − Q2(s_t, a_t))²]\n"
            "where y1 = sum_last(π(·|s_t+1)·(min(Qtarg1(s_t+1, ·), Qtarg2(s_t+1, ·)) − "
            "log π(·|s_t+1)))\n"
            "      y2 = sg(r_t + γ·(y1 − d_t·y1))\n");
  EXPECT_EQ(PrintEquations(DqnGraph()),
            "L_π = E[sum_last(π(·|s_t)·(log π(·|s_t) − Q1(s_t, ·)))]\n"
            "L_Q = E[0.5·(Q1(s_t, a_t) − (r_t + γ·(y1 − d_t·y1)))²]\n"
            "where y1 = max_last(Qtarg1(s_t+1, ·))\n");
}

TEST(DiscreteWarmStartTest, AGraphForOneSpaceIsRefusedOnTheOther) {
  try {
    CheckInputsOffered(DqnGraph(), {.done = true}, "dqn.json", "pendulum");
    FAIL() << "no error";
  } catch (const GraphError& e) {
    EXPECT_STREQ(e.what(),
                 "dqn.json: the graph is typed for discrete actions; the task pendulum has "
                 "continuous actions");
  }
  try {
    CheckInputsOffered(SacGraph(), kCartpole, "sac.json", "cartpole_v1");
    FAIL() << "no error";
  } catch (const GraphError& e) {
    EXPECT_STREQ(e.what(),
                 "sac.json: the graph is typed for continuous actions; the task cartpole_v1 has "
                 "discrete actions");
  }
  // the same nodes typed for continuous actions do not validate: q_values needs per-action
  // critics
  const Graph as_continuous = Graph::FromNodes(DqnGraph().nodes());
  try {
    Validate(as_continuous);
    FAIL() << "no error";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("q_values needs discrete actions"), std::string::npos)
        << e.what();
  }
  // the shared ops hold in both spaces: SAC's nodes typed for discrete actions are a valid
  // (other) graph, ã a sampled index; only the space tells the two apart
  const Graph sac_nodes_discrete = Graph::FromNodes(SacGraph().nodes(), ActionSpace::kDiscrete);
  EXPECT_EQ(Validate(sac_nodes_discrete)[11],
            ValueType::Action(ActionSpace::kDiscrete));  // node 11: sample
  EXPECT_NE(sac_nodes_discrete, SacGraph());
}

TEST(DiscreteWarmStartTest, GraphFilesSayTheirSpaceAndContinuousOnesDoNot) {
  const std::string text = GraphToJson(DqnRegGraph());
  EXPECT_NE(text.find("\"action_space\": \"discrete\""), std::string::npos);
  EXPECT_EQ(GraphFromJson(text, "dqn_reg.json"), DqnRegGraph());
  EXPECT_EQ(GraphToJson(SacGraph()).find("action_space"), std::string::npos);
  std::string bad = text;
  bad.replace(bad.find("\"discrete\""), 10, "\"binary\"");
  try {
    GraphFromJson(bad, "x.json");
    FAIL() << "no error";
  } catch (const GraphError& e) {
    EXPECT_STREQ(e.what(),
                 "x.json: field 'action_space': expected \"continuous\" or \"discrete\", got "
                 "\"binary\"");
  }
}

TEST(DiscreteWarmStartTest, RandomNodesUseTheDiscreteOpsOnlyInDiscreteGraphs) {
  EXPECT_EQ(OperationOps(ActionSpace::kDiscrete).size(), OperationOps().size() + 3);
  for (Op op : OperationOps()) {
    EXPECT_TRUE(op != Op::kQValues && op != Op::kLogProbs && op != Op::kProbs);
  }
  const std::vector<ValueType> types = Validate(DqnGraph());
  Rng rng(3);
  int per_action = 0;
  for (int k = 0; k < 2000; ++k) {
    std::optional<Node> node = RandomOpNode(types, rng);
    ASSERT_TRUE(node.has_value());
    std::vector<ValueType> operands;
    for (int from : node->inputs) operands.push_back(types[from]);
    const TypeCheck check = CheckTypes(node->op, operands);
    ASSERT_TRUE(check.type.has_value()) << Info(node->op).name << ": " << check.error;
    per_action += node->op == Op::kQValues || node->op == Op::kLogProbs || node->op == Op::kProbs;
  }
  EXPECT_GT(per_action, 0);
}

}  // namespace
}  // namespace metapg
