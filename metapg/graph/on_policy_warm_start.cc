#include "metapg/graph/on_policy_warm_start.h"

namespace metapg {
namespace {

struct OnPolicyNodes {
  int pi, s, a, gamma, v, logp_old, v_old, adv, ret, eps;
};

OnPolicyNodes Inputs(const Graph& g) {
  return {static_cast<int>(Op::kPolicy), static_cast<int>(Op::kState),
          static_cast<int>(Op::kAction), static_cast<int>(Op::kDiscount),
          g.input_index(Op::kValueNet),  g.input_index(Op::kLogProbOld),
          g.input_index(Op::kValueOld),  g.input_index(Op::kAdvantage),
          g.input_index(Op::kReturn),    g.input_index(Op::kClipEpsilon)};
}

// 0.01·E[Σ_a π log π] = −0.01·E[H], the entropy bonus as a term of L_π.
int EntropyPenalty(Graph& g, int dist) {
  const int probs = g.Add(Op::kProbs, {dist});
  const int log_probs = g.Add(Op::kLogProbs, {dist});
  const int plogp = g.Add(Op::kMul2, {probs, log_probs});
  const int neg_entropy = g.Add(Op::kSumLast, {plogp});
  return g.Add(Op::kScale0p01, {g.Add(Op::kMeanAll, {neg_entropy})});
}

Graph BuildPpo(ActionSpace space, bool entropy) {
  Graph g = Graph::WithInputs({.on_policy = true, .action_space = space});
  const OnPolicyNodes in = Inputs(g);
  // policy loss
  const int dist = g.Add(Op::kActionDist, {in.pi, in.s});
  const int log_pi = g.Add(Op::kLogProb, {dist, in.a});
  const int ratio = g.Add(Op::kExp, {g.Add(Op::kSub, {log_pi, in.logp_old})});
  const int centered = g.Add(Op::kSub, {in.adv, g.Add(Op::kMeanAll, {in.adv})});
  const int norm_adv = g.Add(Op::kDiv, {centered, g.Add(Op::kStdAll, {in.adv})});
  const int surrogate = g.Add(Op::kMul2, {ratio, norm_adv});
  const int clipped = g.Add(Op::kMul2, {g.Add(Op::kClipRatio, {ratio, in.eps}), norm_adv});
  const int objective = g.Add(Op::kMeanAll, {g.Add(Op::kMin2, {surrogate, clipped})});
  int policy_loss = g.Add(Op::kNeg, {objective});
  if (entropy) policy_loss = g.Add(Op::kAdd2, {policy_loss, EntropyPenalty(g, dist)});
  // value loss
  const int value = g.Add(Op::kStateValue, {in.v, in.s});
  const int unclipped = g.Add(Op::kSquaredDiff, {value, in.ret});
  const int step = g.Add(Op::kClipEpsilonRange, {g.Add(Op::kSub, {value, in.v_old}), in.eps});
  const int value_clipped = g.Add(Op::kAdd2, {in.v_old, step});
  const int clipped_error = g.Add(Op::kSquaredDiff, {value_clipped, in.ret});
  const int value_mse = g.Add(Op::kMeanAll, {g.Add(Op::kMax2, {unclipped, clipped_error})});
  const int critic_loss = g.Add(Op::kScale0p5, {g.Add(Op::kScale0p5, {value_mse})});
  g.AddOutputs(policy_loss, critic_loss);
  return g;
}

}  // namespace

Graph PpoGraph() { return BuildPpo(ActionSpace::kDiscrete, /*entropy=*/true); }

Graph PpoContinuousGraph() { return BuildPpo(ActionSpace::kContinuous, /*entropy=*/false); }

Graph A2cGraph() {
  Graph g = Graph::WithInputs({.on_policy = true, .action_space = ActionSpace::kDiscrete});
  const OnPolicyNodes in = Inputs(g);
  const int dist = g.Add(Op::kActionDist, {in.pi, in.s});
  const int log_pi = g.Add(Op::kLogProb, {dist, in.a});
  const int objective = g.Add(Op::kMeanAll, {g.Add(Op::kMul2, {log_pi, in.adv})});
  const int policy_loss = g.Add(Op::kSub, {EntropyPenalty(g, dist), objective});
  const int value = g.Add(Op::kStateValue, {in.v, in.s});
  const int mse = g.Add(Op::kMeanAll, {g.Add(Op::kSquaredDiff, {value, in.ret})});
  g.AddOutputs(policy_loss, g.Add(Op::kScale0p5, {mse}));
  return g;
}

}  // namespace metapg
