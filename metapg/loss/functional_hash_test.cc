#include "metapg/loss/functional_hash.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <set>

#include "metapg/core/rng.h"
#include "metapg/graph/random_node.h"
#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

// SAC node indices (warm_start.cc): 10 π(·|s_t), 11 ã_t, 12 log π(ã_t|s_t), 13 Q1(s_t, ã_t),
// 14 Q2(s_t, ã_t), 15 min, 16 policy term, 17 E[.], 18 π(·|s_t+1), 19 ã_t+1, 20 log π,
// 21-22 Qtarg_i(s_t+1, ã_t+1), 23 min, 24 soft value, 25 γ·, 26 r +, 27 sg, 28-29 Q_i(s_t, a_t),
// 30-31 squared errors, 32-33 means, 34 sum, 35-36 outputs.
std::string HashOf(const Graph& g) {
  const FunctionalHash h = ComputeFunctionalHash(g);
  EXPECT_TRUE(h.valid) << h.reason;
  return h.hex();
}

// Inserts `node` before index `at`, shifting later references; returns the graph.
Graph InsertBefore(const Graph& g, int at, Node node) {
  std::vector<Node> nodes;
  for (int i = 0; i < g.size(); ++i) {
    if (i == at) nodes.push_back(node);
    Node copy = g.node(i);
    for (int& from : copy.inputs) from += from >= at ? 1 : 0;
    nodes.push_back(copy);
  }
  return Graph::FromNodes(nodes);
}

TEST(FunctionalHashTest, FormOnlyChangesShareAHash) {
  const std::string sac = HashOf(SacGraph());
  EXPECT_EQ(HashOf(WarmStart("sac", 60, 1)), sac) << "padding";
  EXPECT_EQ(HashOf(WarmStart("sac", 60, 2)), sac) << "other padding";

  Graph commuted = SacGraph();
  for (Node& node : commuted.mutable_nodes()) {
    if (Info(node.op).commutative) std::reverse(node.inputs.begin(), node.inputs.end());
  }
  EXPECT_EQ(HashOf(commuted), sac) << "commuted operands";

  // node order: compute Q2(s_t, a_t) before the whole target branch.
  Graph reordered = InsertBefore(SacGraph(), 18, {Op::kQValue, {2, 5, 7}});
  reordered.mutable_nodes()[32].inputs[1] = 18;  // error2 reads the early copy
  Validate(reordered);
  EXPECT_EQ(HashOf(reordered), sac) << "node order";

  // −(−(min Qtarg)) in the target.
  Graph negated = SacGraph();
  Graph with_neg = InsertBefore(negated, 24, {Op::kNeg, {23}});
  with_neg = InsertBefore(with_neg, 25, {Op::kNeg, {24}});
  with_neg.mutable_nodes()[26].inputs[0] = 25;  // soft value reads −(−min)
  Validate(with_neg);
  EXPECT_EQ(HashOf(with_neg), sac) << "double negation";
}

TEST(FunctionalHashTest, FunctionalChangesGetNewHashes) {
  const std::string sac = HashOf(SacGraph());
  std::set<std::string> hashes = {sac};

  Graph no_entropy = SacGraph();  // Eq. 5: the target is min Qtarg, no log π term
  no_entropy.mutable_nodes()[25].inputs[1] = 23;
  EXPECT_TRUE(hashes.insert(HashOf(no_entropy)).second) << "entropy removed from the target";

  Graph target_in_policy = SacGraph();  // Q1 -> Qtarg1 in the policy loss
  target_in_policy.mutable_nodes()[13].inputs[0] = static_cast<int>(Op::kQTarget1);
  EXPECT_TRUE(hashes.insert(HashOf(target_in_policy)).second) << "Qtarg1 in L_π";

  // Eq. 7: atan around the critic errors.
  Graph with_atan = InsertBefore(SacGraph(), 32, {Op::kAtan, {30}});
  with_atan = InsertBefore(with_atan, 33, {Op::kAtan, {31}});
  with_atan.mutable_nodes()[34].inputs[0] = 32;
  with_atan.mutable_nodes()[35].inputs[0] = 33;
  Validate(with_atan);
  EXPECT_TRUE(hashes.insert(HashOf(with_atan)).second) << "atan around the critic error";

  Graph current_action_in_target = SacGraph();  // Eq. 6/7: Qtarg_i(s_t+1, ã_t)
  current_action_in_target.mutable_nodes()[21].inputs[2] = 11;
  current_action_in_target.mutable_nodes()[22].inputs[2] = 11;
  EXPECT_TRUE(hashes.insert(HashOf(current_action_in_target)).second) << "ã_t in the target";

  Graph half_policy_loss = InsertBefore(SacGraph(), 35, {Op::kScale0p5, {17}});
  half_policy_loss.mutable_nodes()[36].inputs[0] = 35;
  EXPECT_TRUE(hashes.insert(HashOf(half_policy_loss)).second) << "L_π scaled by 0.5";
}

TEST(FunctionalHashTest, GraphsThatCannotTrainAreInvalidWithAReason) {
  Graph no_policy = SacGraph();  // L_π = E[Q1(s_t, a_t) ...] reads no policy
  no_policy.mutable_nodes()[35].inputs[0] = 32;
  FunctionalHash h = ComputeFunctionalHash(no_policy);
  EXPECT_FALSE(h.valid);
  EXPECT_NE(h.reason.find("policy"), std::string::npos) << h.reason;

  // L_Q = E[log π(ã_t|s_t)]: no path to the parameters of Q1 or Q2.
  Graph frozen_critics = InsertBefore(SacGraph(), 35, {Op::kMeanAll, {12}});
  frozen_critics.mutable_nodes()[37].inputs[0] = 35;
  h = ComputeFunctionalHash(frozen_critics);
  EXPECT_FALSE(h.valid);
  EXPECT_NE(h.reason.find("critic"), std::string::npos) << h.reason;

  Graph zero_gradient = InsertBefore(SacGraph(), 17, {Op::kStopGradient, {16}});
  zero_gradient.mutable_nodes()[18].inputs[0] = 17;  // E[sg(...)]
  h = ComputeFunctionalHash(zero_gradient);
  EXPECT_FALSE(h.valid);

  Graph exploding = InsertBefore(SacGraph(), 17, {Op::kExp, {16}});  // exp(huge) overflows
  exploding = InsertBefore(exploding, 18, {Op::kScale2, {17}});
  Graph e = exploding;
  for (int k = 0; k < 8; ++k) e = InsertBefore(e, 19 + k, {Op::kExp, {18 + k}});
  e.mutable_nodes()[27].inputs[0] = 26;
  Validate(e);
  h = ComputeFunctionalHash(e);
  EXPECT_FALSE(h.valid);
  EXPECT_NE(h.reason.find("not finite"), std::string::npos) << h.reason;
}

// A random node or edge change of SAC that keeps the graph valid (the product's mutation
// operator comes with evolution; this one only feeds the hash).
Graph RandomVariant(const Graph& base, Rng& rng) {
  for (;;) {
    Graph g = base;
    std::vector<ValueType> types = Validate(g);
    const int first_output = g.size() - kNumOutputs;
    const int target = kNumInputs + static_cast<int>(rng.UniformInt(first_output - kNumInputs));
    if (rng.Bernoulli(0.5)) {
      std::vector<ValueType> earlier(types.begin(), types.begin() + target);
      RandomNodeOptions options;
      options.required_type = types[target];
      std::optional<Node> node = RandomOpNode(earlier, rng, options);
      if (!node) continue;
      g.mutable_nodes()[target] = *node;
    } else {
      Node& node = g.mutable_nodes()[target];
      const int slot = static_cast<int>(rng.UniformInt(node.inputs.size()));
      node.inputs[slot] = static_cast<int>(rng.UniformInt(target));
    }
    try {
      Validate(g);
      return g;
    } catch (const GraphError&) {
    }
  }
}

TEST(FunctionalHashTest, HashesAThousandRandomMutationsOfSac) {
  Rng rng(2024);
  const Graph sac = WarmStart("sac", 60, 0);
  std::set<uint64_t> distinct;
  int valid = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 1000; ++i) {
    Graph g = sac;
    const int mutations = 1 + static_cast<int>(rng.UniformInt(3));
    for (int m = 0; m < mutations; ++m) g = RandomVariant(g, rng);
    const FunctionalHash h = ComputeFunctionalHash(g);
    if (h.valid) {
      ++valid;
      distinct.insert(h.value);
    } else {
      EXPECT_FALSE(h.reason.empty());
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("hashed 1000 mutated graphs in %.3f s (%.3f ms per graph); %d valid, %zu distinct\n",
              seconds, 1000 * seconds / 1000, valid, distinct.size());
  EXPECT_GT(valid, 200);
  EXPECT_GT(distinct.size(), 50u);
}

TEST(FunctionalHashTest, UsingDoneIsAFunctionalChangeHoldingItUnusedIsNot) {
  const std::string sac = HashOf(SacGraph());
  const std::string sac_done = HashOf(SacDoneGraph());
  EXPECT_NE(sac_done, sac);
  EXPECT_EQ(HashOf(WarmStart("sac_done", 60, 3)), sac_done) << "padding";

  // SAC's ops over the inputs and done_t, with done_t read only by a dead node: SAC's hash.
  Graph holding = Graph::WithInputs({.done = true});
  const Graph plain = SacGraph();
  auto shifted = [](std::vector<int> inputs) {
    for (int& from : inputs) from += from >= kNumInputs;
    return inputs;
  };
  for (int i = kNumInputs; i < plain.size() - kNumOutputs; ++i) {
    holding.Add(plain.node(i).op, shifted(plain.node(i).inputs));
  }
  holding.Add(Op::kMul2, {kNumInputs, static_cast<int>(Op::kReward)});
  holding.AddOutputs(plain.node(plain.policy_loss_index()).inputs[0] + 1,
                     plain.node(plain.critic_loss_index()).inputs[0] + 1);
  Validate(holding);
  EXPECT_EQ(HashOf(holding), sac) << "done_t held but unused";

  // the same graph, differing only in that its target reads done_t where it read r_t
  Graph reads_done = holding;
  const int backup = 27;  // r_t + γ·(...) one place later
  ASSERT_EQ(reads_done.node(backup).op, Op::kAdd2);
  for (int& from : reads_done.mutable_nodes()[backup].inputs) {
    if (from == static_cast<int>(Op::kReward)) from = kNumInputs;
  }
  Validate(reads_done);
  EXPECT_NE(HashOf(reads_done), sac) << "d_t in place of r_t";
  EXPECT_NE(HashOf(reads_done), sac_done);
}

// Discrete graphs (issue 23) hash on a batch of action indices; each warm start is valid and
// its own function, padding changes nothing, and the same nodes typed for the other space are
// another function.
TEST(FunctionalHashTest, DiscreteGraphsHashOverTheirOwnBatch) {
  std::set<std::string> hashes;
  for (const char* name : {"sac_discrete", "dqn", "dqn_clipped", "dqn_reg"}) {
    const FunctionalHash h = ComputeFunctionalHash(WarmStart(name, 1));
    ASSERT_TRUE(h.valid) << name << ": " << h.reason;
    EXPECT_EQ(ComputeFunctionalHash(WarmStart(name, 60, 9)).value, h.value) << name;
    hashes.insert(h.hex());
  }
  EXPECT_EQ(hashes.size(), 4u);
  const Graph sac_nodes = Graph::FromNodes(SacGraph().nodes(), ActionSpace::kDiscrete);
  const FunctionalHash discrete_sac = ComputeFunctionalHash(sac_nodes);
  ASSERT_TRUE(discrete_sac.valid) << discrete_sac.reason;
  EXPECT_NE(discrete_sac.value, ComputeFunctionalHash(SacGraph()).value);
  EXPECT_EQ(hashes.count(discrete_sac.hex()), 0u);
}

// On-policy graphs (issue 24) hash on a rollout probe: each warm start is valid, padding
// changes nothing, the value loss shows (PPO without value clipping is another function), and
// a graph without v's parameters in its critic loss is invalid with a reason.
TEST(FunctionalHashTest, OnPolicyGraphsHashOverARolloutProbe) {
  std::set<std::string> hashes;
  for (const char* name : {"ppo", "ppo_continuous", "a2c"}) {
    const FunctionalHash h = ComputeFunctionalHash(WarmStart(name, 1));
    ASSERT_TRUE(h.valid) << name << ": " << h.reason;
    EXPECT_EQ(ComputeFunctionalHash(WarmStart(name, 60, 5)).value, h.value) << name;
    hashes.insert(h.hex());
  }
  EXPECT_EQ(hashes.size(), 3u);

  // L_Q = 0.5·0.5·E[(V − R)²]: PPO's critic loss without the clipped branch
  Graph unclipped = WarmStart("ppo", 1);
  const int critic_output = unclipped.critic_loss_index();
  const int outer = unclipped.node(critic_output).inputs[0];
  const int inner = unclipped.node(outer).inputs[0];
  const int mean = unclipped.node(inner).inputs[0];
  const int max = unclipped.node(mean).inputs[0];
  ASSERT_EQ(unclipped.node(max).op, Op::kMax2);
  unclipped.mutable_nodes()[mean].inputs[0] = unclipped.node(max).inputs[0];
  const FunctionalHash h = ComputeFunctionalHash(unclipped);
  ASSERT_TRUE(h.valid) << h.reason;
  EXPECT_EQ(hashes.count(h.hex()), 0u) << "the probe's values leave the clip range";

  // the critic loss reading only the rollout's returns trains nothing
  Graph no_value = WarmStart("ppo", 1);
  const int critic_source = no_value.node(no_value.critic_loss_index()).inputs[0];
  no_value.mutable_nodes()[critic_source] = {Op::kMeanAll, {no_value.input_index(Op::kReturn)}};
  const FunctionalHash invalid = ComputeFunctionalHash(no_value);
  EXPECT_FALSE(invalid.valid);
  EXPECT_NE(invalid.reason.find("v"), std::string::npos) << invalid.reason;
}

// A pruned on-policy graph may hold some of the on-policy inputs and not v: here L_Q fits Q1 to
// ret_t and L_π is A2C's, so only adv_t and ret_t remain. It hashes on the rollout probe.
TEST(FunctionalHashTest, AGraphHoldingSomeOnPolicyInputsHashesOnTheProbe) {
  Graph g = Graph::WithInputs({.on_policy = true, .action_space = ActionSpace::kDiscrete});
  const int dist = g.Add(Op::kActionDist, {0, static_cast<int>(Op::kState)});
  const int log_pi = g.Add(Op::kLogProb, {dist, static_cast<int>(Op::kAction)});
  const int objective =
      g.Add(Op::kMeanAll, {g.Add(Op::kMul2, {log_pi, g.input_index(Op::kAdvantage)})});
  const int q = g.Add(Op::kQValue, {static_cast<int>(Op::kQ1), static_cast<int>(Op::kState),
                                    static_cast<int>(Op::kAction)});
  const int fit = g.Add(Op::kMeanAll, {g.Add(Op::kSquaredDiff, {q, g.input_index(Op::kReturn)})});
  g.AddOutputs(g.Add(Op::kNeg, {objective}), fit);
  const Graph pruned = Prune(g);
  ASSERT_EQ(pruned.input_index(Op::kValueNet), -1);
  ASSERT_GE(pruned.input_index(Op::kAdvantage), 0);
  const FunctionalHash h = ComputeFunctionalHash(pruned);
  ASSERT_TRUE(h.valid) << h.reason;
  EXPECT_EQ(h.value, ComputeFunctionalHash(g).value) << "pruning changes nothing";
}

TEST(FunctionalHashTest, IsDeterministic) {
  const Graph g = WarmStart("sac", 60, 9);
  EXPECT_EQ(ComputeFunctionalHash(g).value, ComputeFunctionalHash(g).value);
  EXPECT_EQ(ComputeFunctionalHash(g).hex().size(), 16u);
}

}  // namespace
}  // namespace metapg
