#include "metapg/graph/warm_start.h"

#include "metapg/core/check.h"
#include "metapg/core/rng.h"
#include "metapg/graph/discrete_warm_start.h"
#include "metapg/graph/on_policy_warm_start.h"
#include "metapg/graph/random_node.h"

namespace metapg {

namespace {

// SAC; with inputs.done, the bootstrap term is multiplied by (1 − done_t), written
// v − done_t·v since the language has no constants.
Graph BuildSac(const GraphInputs& inputs) {
  Graph g = Graph::WithInputs(inputs);
  const int pi = static_cast<int>(Op::kPolicy);
  const int q1 = static_cast<int>(Op::kQ1);
  const int q2 = static_cast<int>(Op::kQ2);
  const int qt1 = static_cast<int>(Op::kQTarget1);
  const int qt2 = static_cast<int>(Op::kQTarget2);
  const int s = static_cast<int>(Op::kState);
  const int s1 = static_cast<int>(Op::kNextState);
  const int a = static_cast<int>(Op::kAction);
  const int r = static_cast<int>(Op::kReward);
  const int gamma = static_cast<int>(Op::kDiscount);

  // policy loss (Eq. 8)
  const int dist = g.Add(Op::kActionDist, {pi, s});
  const int a_tilde = g.Add(Op::kSample, {dist});
  const int log_pi = g.Add(Op::kLogProb, {dist, a_tilde});
  const int q1_pi = g.Add(Op::kQValue, {q1, s, a_tilde});
  const int q2_pi = g.Add(Op::kQValue, {q2, s, a_tilde});
  const int min_q_pi = g.Add(Op::kMin2, {q1_pi, q2_pi});
  const int policy_term = g.Add(Op::kSub, {log_pi, min_q_pi});
  const int policy_loss = g.Add(Op::kMeanAll, {policy_term});

  // critic loss (Eq. 9)
  const int next_dist = g.Add(Op::kActionDist, {pi, s1});
  const int next_a = g.Add(Op::kSample, {next_dist});
  const int next_log_pi = g.Add(Op::kLogProb, {next_dist, next_a});
  const int qt1_next = g.Add(Op::kQValue, {qt1, s1, next_a});
  const int qt2_next = g.Add(Op::kQValue, {qt2, s1, next_a});
  const int min_qt = g.Add(Op::kMin2, {qt1_next, qt2_next});
  const int soft_value = g.Add(Op::kSub, {min_qt, next_log_pi});
  int bootstrap = soft_value;
  if (inputs.done) {
    const int done = g.input_index(Op::kDone);
    const int terminal_value = g.Add(Op::kMul2, {done, soft_value});
    bootstrap = g.Add(Op::kSub, {soft_value, terminal_value});
  }
  const int discounted = g.Add(Op::kMul2, {gamma, bootstrap});
  const int backup = g.Add(Op::kAdd2, {r, discounted});
  const int target = g.Add(Op::kStopGradient, {backup});
  const int q1_sa = g.Add(Op::kQValue, {q1, s, a});
  const int q2_sa = g.Add(Op::kQValue, {q2, s, a});
  const int error1 = g.Add(Op::kSquaredDiff, {target, q1_sa});
  const int error2 = g.Add(Op::kSquaredDiff, {target, q2_sa});
  const int mse1 = g.Add(Op::kMeanAll, {error1});
  const int mse2 = g.Add(Op::kMeanAll, {error2});
  const int critic_loss = g.Add(Op::kAdd2, {mse1, mse2});

  g.AddOutputs(policy_loss, critic_loss);
  return g;
}

}  // namespace

Graph SacGraph() { return BuildSac({}); }

Graph SacDoneGraph() { return BuildSac({.done = true}); }

Graph PadGraph(const Graph& graph, int max_size, uint64_t seed) {
  if (graph.size() >= max_size) return graph;
  std::vector<ValueType> types = Validate(graph);
  const int first_output = graph.size() - kNumOutputs;
  std::vector<Node> nodes(graph.nodes().begin(), graph.nodes().begin() + first_output);
  types.resize(first_output);
  // outputs sit at the end, so their indices shift; the sources they read do not.
  Rng rng(DeriveSeed({seed, HashString("pad-graph")}));
  while (static_cast<int>(nodes.size()) + kNumOutputs < max_size) {
    std::optional<Node> node = RandomOpNode(types, rng);
    METAPG_CHECK(node.has_value()) << "no valid padding node found";
    const std::vector<ValueType> operand_types = [&] {
      std::vector<ValueType> t;
      for (int from : node->inputs) t.push_back(types[from]);
      return t;
    }();
    types.push_back(*CheckTypes(node->op, operand_types).type);
    nodes.push_back(std::move(*node));
  }
  for (int i = first_output; i < graph.size(); ++i) nodes.push_back(graph.node(i));
  return Graph::FromNodes(std::move(nodes), graph.action_space());
}

bool IsWarmStartName(std::string_view name) {
  for (std::string_view known : {"sac", "sac_done", "sac_discrete", "dqn", "dqn_clipped", "dqn_reg",
                                 "ppo", "ppo_continuous", "a2c"}) {
    if (name == known) return true;
  }
  return false;
}

std::string DefaultWarmStart(ActionSpace space, TrainerFamily family) {
  const bool discrete = space == ActionSpace::kDiscrete;
  if (family == TrainerFamily::kOnPolicy) return discrete ? "ppo" : "ppo_continuous";
  return discrete ? "sac_discrete" : "sac";
}

std::string WarmStartForActions(std::string_view name, ActionSpace space) {
  if (name == "ppo" && space == ActionSpace::kContinuous) return "ppo_continuous";
  return std::string(name);
}

Graph WarmStart(std::string_view name, int max_size, uint64_t seed) {
  if (name == "sac") return PadGraph(SacGraph(), max_size, seed);
  if (name == "sac_done") return PadGraph(SacDoneGraph(), max_size, seed);
  if (name == "sac_discrete") return PadGraph(DiscreteSacGraph(), max_size, seed);
  if (name == "dqn") return PadGraph(DqnGraph(), max_size, seed);
  if (name == "dqn_clipped") return PadGraph(DqnClippedGraph(), max_size, seed);
  if (name == "dqn_reg") return PadGraph(DqnRegGraph(), max_size, seed);
  if (name == "ppo") return PadGraph(PpoGraph(), max_size, seed);
  if (name == "ppo_continuous") return PadGraph(PpoContinuousGraph(), max_size, seed);
  if (name == "a2c") return PadGraph(A2cGraph(), max_size, seed);
  throw InputError("unknown warm start '" + std::string(name) +
                   "'; known: sac, sac_done, sac_discrete, dqn, dqn_clipped, dqn_reg, ppo, "
                   "ppo_continuous, a2c");
}

}  // namespace metapg
