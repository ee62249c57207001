#include "metapg/graph/offered_inputs.h"

#include <gtest/gtest.h>

#include "metapg/graph/canonical.h"
#include "metapg/graph/dot_printer.h"
#include "metapg/graph/equation_printer.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

constexpr int kDoneIndex = kNumInputs;  // right after the ten

TEST(GraphInputsTest, ThePaperTasksOfferTheTenAndATerminatingTaskAddsDone) {
  EXPECT_EQ(InputOps({}).size(), 10u);
  const std::vector<Op> with_done = InputOps({.done = true});
  ASSERT_EQ(with_done.size(), 11u);
  EXPECT_EQ(with_done[kDoneIndex], Op::kDone);
  EXPECT_EQ(ToString(GraphInputs{}), "the paper's ten inputs");
  EXPECT_EQ(ToString(GraphInputs{.done = true}), "the paper's ten inputs and done_t");
  EXPECT_EQ(Info(Op::kDone).input_type, ValueType::Tensor(Shape::kBatch));
  EXPECT_EQ(Info(Op::kDone).role, OpRole::kInput);
}

TEST(GraphInputsTest, AGraphHoldsTheOptionalInputsRightAfterTheTen) {
  const Graph paper = Graph::WithInputs();
  EXPECT_EQ(paper.num_inputs(), 10);
  EXPECT_EQ(paper.inputs(), GraphInputs{});
  EXPECT_EQ(paper.input_index(Op::kDone), -1);
  const Graph done = Graph::WithInputs({.done = true});
  EXPECT_EQ(done.num_inputs(), 11);
  EXPECT_TRUE(done.inputs().done);
  EXPECT_EQ(done.input_index(Op::kDone), kDoneIndex);
  EXPECT_EQ(done.input_index(Op::kReward), static_cast<int>(Op::kReward));
}

TEST(GraphInputsTest, ValidateRefusesAMisplacedOrRepeatedOptionalInput) {
  Graph after_op = SacGraph();
  after_op.mutable_nodes().insert(after_op.mutable_nodes().begin() + 12, Node{Op::kDone, {}});
  try {
    Validate(after_op);
    FAIL() << "a done_t after an operation validated";
  } catch (const GraphError& e) {
    EXPECT_EQ(std::string(e.what()),
              "node 12 (done_t): an optional input comes right after the ten inputs, before any "
              "operation");
  }
  Graph twice = SacDoneGraph();
  twice.mutable_nodes().insert(twice.mutable_nodes().begin() + 11, Node{Op::kDone, {}});
  for (size_t i = 12; i < twice.nodes().size(); ++i) {
    for (int& from : twice.mutable_nodes()[i].inputs) from += from >= 11;
  }
  EXPECT_THROW(
      {
        try {
          Validate(twice);
        } catch (const GraphError& e) {
          EXPECT_NE(std::string(e.what()).find("node 11 (done_t): each optional input appears "
                                               "at most once"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      GraphError);
}

TEST(SacDoneTest, MultipliesTheBootstrapByOneMinusDone) {
  const Graph g = SacDoneGraph();
  Validate(g);
  EXPECT_EQ(g.size(), SacGraph().size() + 3);  // done_t and two ops
  EXPECT_EQ(PrintEquations(g),
            "L_π = E[log π(ã_t|s_t) − min(Q1(s_t, ã_t), Q2(s_t, ã_t))]\n"
            "L_Q = E[(y2 − Q1(s_t, a_t))²] + E[(y2 − Q2(s_t, a_t))²]\n"
            "where ã_t ~ π(·|s_t)\n"
            "      ã_t+1 ~ π(·|s_t+1)\n"
            "      y1 = min(Qtarg1(s_t+1, ã_t+1), Qtarg2(s_t+1, ã_t+1)) − log π(ã_t+1|s_t+1)\n"
            "      y2 = sg(r_t + γ·(y1 − d_t·y1))\n");
  // SAC's ops one place later (after done_t), with v − d_t·v inserted before γ·v
  const Graph sac = SacGraph();
  const int soft_value = 25;
  EXPECT_EQ(g.node(soft_value + 1), (Node{Op::kMul2, {kDoneIndex, soft_value}}));
  EXPECT_EQ(g.node(soft_value + 2), (Node{Op::kSub, {soft_value, soft_value + 1}}));
  EXPECT_EQ(g.node(soft_value + 3),
            (Node{Op::kMul2, {static_cast<int>(Op::kDiscount), soft_value + 2}}));
  for (int i = kNumInputs; i < sac.size(); ++i) {
    const int j = i + 1 + (i + 1 > soft_value ? 2 : 0);
    EXPECT_EQ(g.node(j).op, sac.node(i).op) << "sac node " << i;
  }
  EXPECT_EQ(WarmStart("sac_done", 0), g);
  EXPECT_EQ(WarmStart("sac_done", 60, 1).size(), 60);
  Validate(WarmStart("sac_done", 60, 1));
}

TEST(SacDoneTest, DotDrawsDoneAsAnInputBox) {
  const std::string dot = PrintDot(SacDoneGraph());
  EXPECT_NE(dot.find("n10 [label=\"d_t\", shape=box]"), std::string::npos) << dot;
  EXPECT_NE(dot.find("n10 -> n"), std::string::npos) << dot;
  EXPECT_EQ(PrintDot(SacGraph()).find("d_t"), std::string::npos);
}

TEST(SacDoneTest, GraphFileRoundTripsDone) {
  const Graph g = WarmStart("sac_done", 60, 2);
  const std::string text = GraphToJson(g);
  EXPECT_NE(text.find("{\"id\":10,\"op\":\"done_t\"}"), std::string::npos) << text;
  EXPECT_EQ(GraphFromJson(text, "sac_done.json"), g);
  EXPECT_EQ(GraphToJson(SacGraph()).find("done_t"), std::string::npos);
}

TEST(OfferedInputsTest, AFileUsingDoneIsRefusedOnATaskThatNeverTerminates) {
  const Graph g = GraphFromJson(GraphToJson(SacDoneGraph()), "mine.json");
  try {
    CheckInputsOffered(g, {}, "mine.json", "pendulum");
    FAIL() << "a graph using done_t was accepted on a task without terminations";
  } catch (const GraphError& e) {
    EXPECT_EQ(std::string(e.what()),
              "mine.json: node 10 (done_t): the task pendulum does not offer this input; it "
              "offers the paper's ten inputs");
  }
  EXPECT_NO_THROW(CheckInputsOffered(g, {.done = true}, "mine.json", "cartpole_v1"));
  EXPECT_NO_THROW(CheckInputsOffered(SacGraph(), {.done = true}, "sac", "cartpole_v1"));
}

// SAC's ops over the inputs of `inputs`, with padding that reads done_t where it is held.
Graph SacHoldingDone() {
  Graph g = Graph::WithInputs({.done = true});
  const Graph sac = SacGraph();
  for (int i = kNumInputs; i < sac.size() - kNumOutputs; ++i) {
    std::vector<int> inputs = sac.node(i).inputs;
    for (int& from : inputs) from += from >= kNumInputs;
    g.Add(sac.node(i).op, inputs);
  }
  const int dead = g.Add(Op::kAdd2, {kDoneIndex, static_cast<int>(Op::kReward)});
  g.Add(Op::kNeg, {dead});
  g.AddOutputs(sac.node(sac.policy_loss_index()).inputs[0] + 1,
               sac.node(sac.critic_loss_index()).inputs[0] + 1);
  return g;
}

TEST(OfferedInputsTest, AnUnusedDoneIsNoErrorAndIsDroppedByPruning) {
  const Graph g = SacHoldingDone();
  Validate(g);
  EXPECT_NO_THROW(CheckInputsOffered(g, {}, "unused.json", "pendulum"));
  EXPECT_EQ(Canonicalize(g), Canonicalize(SacGraph()));
  EXPECT_EQ(Prune(g), SacGraph());
  EXPECT_EQ(PrintEquations(g), PrintEquations(SacGraph()));
}

TEST(OfferedInputsTest, FittingAddsOrDropsDoneAndKeepsWhatTheGraphComputes) {
  const Graph sac = WarmStart("sac", 60, 4);
  EXPECT_EQ(WithOfferedInputs(sac, {}), sac);  // the paper's layout, unchanged
  const Graph lifted = WithOfferedInputs(sac, {.done = true});
  Validate(lifted);
  EXPECT_EQ(lifted.num_inputs(), 11);
  EXPECT_EQ(lifted.size(), sac.size() + 1);
  EXPECT_EQ(Canonicalize(lifted), Canonicalize(sac));
  EXPECT_EQ(WithOfferedInputs(lifted, {}), sac);

  const Graph holding = SacHoldingDone();
  const Graph dropped = WithOfferedInputs(holding, {});
  Validate(dropped);
  EXPECT_EQ(dropped.num_inputs(), 10);
  EXPECT_EQ(Canonicalize(dropped), Canonicalize(SacGraph()));
  // the dead node that read done_t now reads r_t, the first input of its type
  const Node& dead = dropped.node(dropped.size() - kNumOutputs - 2);
  EXPECT_EQ(dead.op, Op::kAdd2);
  EXPECT_EQ(dead.inputs[0], static_cast<int>(Op::kReward));
}

}  // namespace
}  // namespace metapg
