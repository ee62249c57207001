#include "metapg/graph/discrete_warm_start.h"

namespace metapg {
namespace {

constexpr int kPi = static_cast<int>(Op::kPolicy);
constexpr int kQ1 = static_cast<int>(Op::kQ1);
constexpr int kQ2 = static_cast<int>(Op::kQ2);
constexpr int kQt1 = static_cast<int>(Op::kQTarget1);
constexpr int kQt2 = static_cast<int>(Op::kQTarget2);
constexpr int kS = static_cast<int>(Op::kState);
constexpr int kS1 = static_cast<int>(Op::kNextState);
constexpr int kA = static_cast<int>(Op::kAction);
constexpr int kR = static_cast<int>(Op::kReward);
constexpr int kGamma = static_cast<int>(Op::kDiscount);

Graph DiscreteInputs() {
  return Graph::WithInputs({.done = true, .action_space = ActionSpace::kDiscrete});
}

// x − d_t·x, i.e. (1 − d_t)·x.
int NotDone(Graph& g, int x) {
  const int terminal = g.Add(Op::kMul2, {g.input_index(Op::kDone), x});
  return g.Add(Op::kSub, {x, terminal});
}

// E[Σ_a π(a|s)·(log π(a|s) − q(a))] for the [batch, actions] node q.
int ExpectedPolicyTerm(Graph& g, int dist, int q) {
  const int log_pi = g.Add(Op::kLogProbs, {dist});
  const int pi = g.Add(Op::kProbs, {dist});
  const int term = g.Add(Op::kSub, {log_pi, q});
  const int weighted = g.Add(Op::kMul2, {pi, term});
  return g.Add(Op::kMeanAll, {g.Add(Op::kSumLast, {weighted})});
}

// L_π distilling Q1 into the policy (the DQN graphs).
int DistillQ1(Graph& g) {
  const int dist = g.Add(Op::kActionDist, {kPi, kS});
  return ExpectedPolicyTerm(g, dist, g.Add(Op::kQValues, {kQ1, kS}));
}

// The pieces of Co-Reyes' target: Q1(s_t, a_t), m = max_a Qtarg1(s_t+1, a), (1 − d_t)·m, Y.
struct DqnTarget {
  int q;
  int max_next;
  int bootstrap;
  int y;
};
DqnTarget AddDqnTarget(Graph& g) {
  DqnTarget t;
  t.q = g.Add(Op::kQValue, {kQ1, kS, kA});
  t.max_next = g.Add(Op::kMaxLast, {g.Add(Op::kQValues, {kQt1, kS1})});
  t.bootstrap = NotDone(g, t.max_next);
  t.y = g.Add(Op::kAdd2, {kR, g.Add(Op::kMul2, {kGamma, t.bootstrap})});
  return t;
}

}  // namespace

Graph DiscreteSacGraph() {
  Graph g = DiscreteInputs();
  // policy loss
  const int dist = g.Add(Op::kActionDist, {kPi, kS});
  const int min_q =
      g.Add(Op::kMin2, {g.Add(Op::kQValues, {kQ1, kS}), g.Add(Op::kQValues, {kQ2, kS})});
  const int policy_loss = ExpectedPolicyTerm(g, dist, min_q);
  // critic loss
  const int next_dist = g.Add(Op::kActionDist, {kPi, kS1});
  const int min_qt =
      g.Add(Op::kMin2, {g.Add(Op::kQValues, {kQt1, kS1}), g.Add(Op::kQValues, {kQt2, kS1})});
  const int soft = g.Add(Op::kSub, {min_qt, g.Add(Op::kLogProbs, {next_dist})});
  const int weighted = g.Add(Op::kMul2, {g.Add(Op::kProbs, {next_dist}), soft});
  const int value = g.Add(Op::kSumLast, {weighted});
  const int backup = g.Add(Op::kAdd2, {kR, g.Add(Op::kMul2, {kGamma, NotDone(g, value)})});
  const int target = g.Add(Op::kStopGradient, {backup});
  const int mse1 =
      g.Add(Op::kMeanAll, {g.Add(Op::kSquaredDiff, {target, g.Add(Op::kQValue, {kQ1, kS, kA})})});
  const int mse2 =
      g.Add(Op::kMeanAll, {g.Add(Op::kSquaredDiff, {target, g.Add(Op::kQValue, {kQ2, kS, kA})})});
  g.AddOutputs(policy_loss, g.Add(Op::kAdd2, {mse1, mse2}));
  return g;
}

Graph DqnGraph() {
  Graph g = DiscreteInputs();
  const int policy_loss = DistillQ1(g);
  const DqnTarget t = AddDqnTarget(g);
  const int half = g.Add(Op::kScale0p5, {g.Add(Op::kSquaredDiff, {t.q, t.y})});
  g.AddOutputs(policy_loss, g.Add(Op::kMeanAll, {half}));
  return g;
}

Graph DqnClippedGraph() {
  Graph g = DiscreteInputs();
  const int policy_loss = DistillQ1(g);
  const DqnTarget t = AddDqnTarget(g);
  const int delta = g.Add(Op::kSub, {t.q, t.y});
  const int first = g.Add(Op::kMax2, {t.q, g.Add(Op::kAdd2, {g.Add(Op::kSquare, {delta}), t.y})});
  const int discounted_square = g.Add(Op::kMul3, {kGamma, t.bootstrap, t.max_next});
  const int second = g.Add(Op::kMax2, {delta, discounted_square});
  g.AddOutputs(policy_loss, g.Add(Op::kMeanAll, {g.Add(Op::kAdd2, {first, second})}));
  return g;
}

Graph DqnRegGraph() {
  Graph g = DiscreteInputs();
  const int policy_loss = DistillQ1(g);
  const DqnTarget t = AddDqnTarget(g);
  const int delta = g.Add(Op::kSub, {t.q, t.y});
  const int loss = g.Add(Op::kAdd2, {g.Add(Op::kScale0p1, {t.q}), g.Add(Op::kSquare, {delta})});
  g.AddOutputs(policy_loss, g.Add(Op::kMeanAll, {loss}));
  return g;
}

}  // namespace metapg
