#include "metapg/search/mutation.h"

#include <gtest/gtest.h>

#include <map>

#include "metapg/graph/offered_inputs.h"
#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

TEST(MutationTest, NodeEdgeSplitAndNodeCountsFollowAppendixE) {
  const Graph parent = WarmStart("sac", 60, 1);
  Rng rng(12345);
  const int draws = 10000;
  int node = 0;
  std::map<int, int> counts;
  int changed = 0;
  for (int i = 0; i < draws; ++i) {
    const MutationResult r = Mutate(parent, rng);
    ASSERT_NO_THROW(Validate(r.child));
    for (int k = 0; k < kNumInputs; ++k) ASSERT_EQ(r.child.node(k), parent.node(k));
    ASSERT_EQ(r.child.node(r.child.policy_loss_index()).op, Op::kPolicyLoss);
    ASSERT_EQ(r.child.node(r.child.critic_loss_index()).op, Op::kCriticLoss);
    changed += !(r.child == parent);
    if (r.kind == MutationKind::kNode) {
      ++node;
      ++counts[r.count];
    } else {
      EXPECT_EQ(r.count, 1);
    }
  }
  // chi-square against 1/2 : 1/2 (1 dof; 10.83 is the 0.1% critical value)
  const double expected = draws / 2.0;
  const double split = 2 * (node - expected) * (node - expected) / expected;
  EXPECT_LT(split, 10.83) << node << " node mutations of " << draws;
  // chi-square of the node counts against 1/2, 1/4, 1/8, 1/16, 1/16 (4 dof; 18.47 at 0.1%)
  const std::map<int, double> p = {{1, .5}, {2, .25}, {4, .125}, {8, .0625}, {16, .0625}};
  double chi = 0;
  for (const auto& [k, pk] : p) {
    const double e = node * pk;
    chi += (counts[k] - e) * (counts[k] - e) / e;
  }
  EXPECT_LT(chi, 18.47);
  EXPECT_EQ(counts.size(), 5u);
  EXPECT_GT(changed, draws * 0.9);  // almost every child differs from its parent
}

TEST(MutationTest, IsDeterministicForASeed) {
  const Graph parent = WarmStart("sac", 60, 2);
  Rng a(7), b(7);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(Mutate(parent, a).child, Mutate(parent, b).child);
}

TEST(MutationTest, EdgeMutationsKeepEveryTypeAndMoveOneEdge) {
  const Graph parent = WarmStart("sac", 60, 3);
  const std::vector<ValueType> before = Validate(parent);
  Rng rng(9);
  MutationOptions edges_only;
  edges_only.node_probability = 0.0;
  for (int i = 0; i < 500; ++i) {
    const MutationResult r = Mutate(parent, rng, edges_only);
    EXPECT_EQ(Validate(r.child), before);
    int moved = 0;
    for (int n = 0; n < parent.size(); ++n) {
      for (size_t s = 0; s < parent.node(n).inputs.size(); ++s) {
        moved += parent.node(n).inputs[s] != r.child.node(n).inputs[s];
      }
      EXPECT_EQ(parent.node(n).op, r.child.node(n).op);
    }
    EXPECT_EQ(moved, 1);
  }
}

}  // namespace
}  // namespace metapg

namespace metapg {
namespace {

// How many of `walks` random walks' children (restarted from `start` every 20 mutations)
// read done_t in a way that reaches an output; every child is checked to hold done_t exactly
// when `inputs` offers it.
int ChildrenUsingDone(const Graph& start, const GraphInputs& inputs, int mutations) {
  MutationOptions options;
  options.inputs = inputs;
  Rng rng(2312);
  Graph graph = start;
  int using_done = 0;
  for (int i = 0; i < mutations; ++i) {
    graph = Mutate(i % 20 == 0 ? start : graph, rng, options).child;
    EXPECT_NO_THROW(Validate(graph));
    EXPECT_EQ(graph.inputs(), inputs) << "mutation " << i;
    const int done = graph.input_index(Op::kDone);
    if (done >= 0 && ReachesOutput(graph)[done]) ++using_done;
  }
  return using_done;
}

TEST(MutationTest, NeverDrawsDoneForATaskWithoutTerminations) {
  EXPECT_EQ(ChildrenUsingDone(WarmStart("sac", 60, 4), {}, 3000), 0);
  // a parent holding done_t unused (saved on a task with terminations) loses it
  Graph holding = WithOfferedInputs(WarmStart("sac", 60, 4), {.done = true});
  ASSERT_EQ(holding.num_inputs(), 11);
  EXPECT_EQ(ChildrenUsingDone(holding, {}, 3000), 0);
}

TEST(MutationTest, DrawsDoneForATaskWithTerminations) {
  // from SAC, which lacks the input, and from sac_done, which uses it
  const int from_sac = ChildrenUsingDone(WarmStart("sac", 60, 4), {.done = true}, 3000);
  EXPECT_GT(from_sac, 30) << "of 3000 children";
  const int from_sac_done = ChildrenUsingDone(WarmStart("sac_done", 60, 4), {.done = true}, 3000);
  EXPECT_GT(from_sac_done, from_sac);
  std::printf("children reading done_t, of 3000: %d from sac, %d from sac_done\n", from_sac,
              from_sac_done);
}

// Discrete graphs (issue 23): every child of a discrete warm start is a valid graph of the
// same space, and mutation draws the discrete-only ops (q_values, log_probs, probs) there.
TEST(MutationTest, MutatesDiscreteGraphsWithinTheirSpace) {
  const GraphInputs cartpole = {.done = true, .action_space = ActionSpace::kDiscrete};
  MutationOptions options;
  options.inputs = cartpole;
  Rng rng(77);
  const Graph start = WarmStart("dqn", 60, 4);
  Graph graph = start;
  int discrete_ops = 0;
  for (int i = 0; i < 2000; ++i) {
    graph = Mutate(i % 20 == 0 ? start : graph, rng, options).child;
    ASSERT_NO_THROW(Validate(graph)) << "mutation " << i;
    ASSERT_EQ(graph.inputs(), cartpole) << "mutation " << i;
    const std::vector<bool> live = ReachesOutput(graph);
    for (int n = graph.num_inputs(); n < graph.size() - kNumOutputs; ++n) {
      const Op op = graph.node(n).op;
      discrete_ops += live[n] && (op == Op::kQValues || op == Op::kLogProbs || op == Op::kProbs);
    }
  }
  EXPECT_GT(discrete_ops, 0);
}

// On-policy graphs (issue 24): the children of ppo keep the on-policy inputs and draw the
// ops over them (state_value, clip_ratio, clip_eps). (Evolution passes the config family's
// inputs; a config naming ppo on the off-policy family is refused before, ExperimentConfigTest.)
TEST(MutationTest, MutatesOnPolicyGraphsWithTheFamilysInputs) {
  const GraphInputs on_policy = {
      .done = true, .on_policy = true, .action_space = ActionSpace::kDiscrete};
  MutationOptions options;
  options.inputs = on_policy;
  Rng rng(78);
  const Graph start = WarmStart("ppo", 60, 4);
  Graph graph = start;
  int on_policy_ops = 0;
  for (int i = 0; i < 2000; ++i) {
    graph = Mutate(i % 20 == 0 ? start : graph, rng, options).child;
    ASSERT_NO_THROW(Validate(graph)) << "mutation " << i;
    ASSERT_EQ(graph.inputs(), on_policy) << "mutation " << i;
    // an on-policy op where the warm start has another node: one mutation drew
    for (int n = graph.num_inputs(); n < graph.size() - kNumOutputs; ++n) {
      const Op op = graph.node(n).op;
      const bool drawn = n >= start.size() - kNumOutputs || !(graph.node(n) == start.node(n));
      on_policy_ops +=
          drawn && (op == Op::kStateValue || op == Op::kClipRatio || op == Op::kClipEpsilonRange);
    }
  }
  EXPECT_GT(on_policy_ops, 0);
}

}  // namespace
}  // namespace metapg
