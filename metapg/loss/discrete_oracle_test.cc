// The discrete warm starts run by the interpreter equal LibTorch computing their losses
// directly (discrete SAC as Christodoulou 2019 writes it, FACTS §10.B; DQN, DQNClipped and
// DQNReg as Co-Reyes et al. 2021, §10.C): both losses and every parameter gradient, on a
// batch where every other next state is terminal, padded and unpadded.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <string>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/discrete_kernels.h"
#include "metapg/loss/loss_program.h"
#include "metapg/loss/torch_sac_reference.h"
#include "metapg/nn/categorical.h"
#include "metapg/nn/network_shapes.h"
#include "metapg/nn/torch_test_util.h"

namespace metapg {
namespace {

using testing_util::ExpectClose;
using testing_util::ToTorch;

constexpr double kTolerance = 1e-5;

struct Batch {
  torch::Tensor s, s1, a, r, d;  // a: int64 indices
};

struct Nets {
  const Mlp& policy;
  const Mlp& critic;
  torch::Tensor p, q1, q2, t1, t2;
};

torch::Tensor Net(const Mlp& mlp, const torch::Tensor& flat, const torch::Tensor& x) {
  return torch_reference::MlpForward(mlp, flat, x);
}

struct Losses {
  torch::Tensor policy, critic;
};

// E[Σ_a π(a|s)·(log π(a|s) − q(s, a))].
torch::Tensor ExpectedPolicyTerm(const Nets& n, const Batch& b, const torch::Tensor& q) {
  const auto logits = Net(n.policy, n.p, b.s);
  const auto log_pi = torch::log_softmax(logits, 1);
  return (log_pi.exp() * (log_pi - q)).sum(1).mean();
}

Losses DiscreteSac(const Nets& n, const Batch& b, double gamma) {
  const auto min_q = torch::minimum(Net(n.critic, n.q1, b.s), Net(n.critic, n.q2, b.s));
  const auto next_log_pi = torch::log_softmax(Net(n.policy, n.p, b.s1), 1);
  const auto min_t = torch::minimum(Net(n.critic, n.t1, b.s1), Net(n.critic, n.t2, b.s1));
  const auto v = (next_log_pi.exp() * (min_t - next_log_pi)).sum(1);
  const auto y = (b.r + gamma * (1 - b.d) * v).detach();
  const auto q1 = Net(n.critic, n.q1, b.s).gather(1, b.a.unsqueeze(1)).squeeze(1);
  const auto q2 = Net(n.critic, n.q2, b.s).gather(1, b.a.unsqueeze(1)).squeeze(1);
  return {ExpectedPolicyTerm(n, b, min_q), (y - q1).pow(2).mean() + (y - q2).pow(2).mean()};
}

// Co-Reyes' pieces: Q1(s, a), m = max_a Qtarg1(s', a), Y = r + γ(1 − d)m.
struct Dqn {
  torch::Tensor q, m, y;
};
Dqn DqnPieces(const Nets& n, const Batch& b, double gamma) {
  Dqn t;
  t.q = Net(n.critic, n.q1, b.s).gather(1, b.a.unsqueeze(1)).squeeze(1);
  t.m = std::get<0>(Net(n.critic, n.t1, b.s1).max(1));
  t.y = b.r + gamma * (1 - b.d) * t.m;
  return t;
}

Losses DqnLosses(const std::string& name, const Nets& n, const Batch& b, double gamma) {
  const auto policy = ExpectedPolicyTerm(n, b, Net(n.critic, n.q1, b.s));
  const Dqn t = DqnPieces(n, b, gamma);
  const auto delta = t.q - t.y;
  if (name == "dqn") return {policy, (0.5 * delta.pow(2)).mean()};
  if (name == "dqn_reg") return {policy, (0.1 * t.q + delta.pow(2)).mean()};
  // dqn_clipped
  return {policy, (torch::maximum(t.q, delta.pow(2) + t.y) +
                   torch::maximum(delta, gamma * (1 - b.d) * t.m.pow(2)))
                      .mean()};
}

void CheckAgainstLibTorch(const std::string& name, int max_size, uint64_t seed) {
  SCOPED_TRACE(name + " padded to " + std::to_string(max_size));
  torch::set_num_threads(1);
  const int batch = 8, obs = 4, actions = 3, hidden = 16;
  const ActionSpace space = ActionSpace::kDiscrete;
  const Mlp policy(PolicyShape(space, obs, actions, {hidden, hidden}));
  const Mlp critic(CriticShape(space, obs, actions, {hidden, hidden}));
  Rng rng(seed);
  auto params = [&](const Mlp& m) {
    std::vector<float> v(m.parameter_count());
    m.Initialize(v.data(), rng);
    return v;
  };
  const std::vector<float> p = params(policy), q1 = params(critic), q2 = params(critic),
                           t1 = params(critic), t2 = params(critic);
  auto fill = [&](size_t n, double lo, double hi) {
    std::vector<float> v(n);
    for (float& x : v) x = static_cast<float>(rng.Uniform(lo, hi));
    return v;
  };
  const std::vector<float> s = fill(batch * obs, -2, 2), s1 = fill(batch * obs, -2, 2),
                           r = fill(batch, 0, 5);
  std::vector<float> a(batch), d(batch);
  for (int i = 0; i < batch; ++i) {
    a[i] = static_cast<float>(rng.UniformInt(actions));
    d[i] = i % 2 == 1 ? 1.0f : 0.0f;
  }

  LossProgram program(WarmStart(name, max_size, seed), policy, critic, {batch, obs, actions});
  ASSERT_TRUE(program.reads_done());
  std::vector<float> gp(p.size()), g1(q1.size()), g2(q2.size());
  StreamNoise noise(seed);
  const LossValues ours = program.Run({s.data(), s1.data(), a.data(), r.data(), 0.99f, d.data()},
                                      {p.data(), q1.data(), q2.data(), t1.data(), t2.data()}, noise,
                                      {gp.data(), g1.data(), g2.data()});

  auto leaf = [](const std::vector<float>& v) {
    return ToTorch(v.data(), {static_cast<int64_t>(v.size())}).requires_grad_();
  };
  const Nets nets{policy, critic, leaf(p), leaf(q1), leaf(q2), leaf(t1), leaf(t2)};
  std::vector<int64_t> index(a.begin(), a.end());
  const Batch b{ToTorch(s.data(), {batch, obs}), ToTorch(s1.data(), {batch, obs}),
                torch::tensor(index, torch::kInt64), ToTorch(r.data(), {batch}),
                ToTorch(d.data(), {batch})};
  const Losses ref =
      name == "sac_discrete" ? DiscreteSac(nets, b, 0.99f) : DqnLosses(name, nets, b, 0.99f);
  EXPECT_NEAR(ours.policy_loss, ref.policy.item<double>(),
              kTolerance * (1 + std::abs(ref.policy.item<double>())));
  EXPECT_NEAR(ours.critic_loss, ref.critic.item<double>(),
              kTolerance * (1 + std::abs(ref.critic.item<double>())));
  const auto policy_grad = torch::autograd::grad({ref.policy}, {nets.p})[0];
  const auto critic_grads =
      torch::autograd::grad({ref.critic}, {nets.q1, nets.q2}, {}, false, false, true);
  ExpectClose(gp.data(), policy_grad, kTolerance, "policy gradient");
  ExpectClose(g1.data(), critic_grads[0], kTolerance, "Q1 gradient");
  if (critic_grads[1].defined()) {
    ExpectClose(g2.data(), critic_grads[1], kTolerance, "Q2 gradient");
  } else {  // the DQN graphs train Q1 only
    for (float g : g2) ASSERT_EQ(g, 0.0f);
  }
  double policy_norm = 0.0;
  for (float g : gp) policy_norm += double{g} * g;
  EXPECT_GT(policy_norm, 0.0) << "the check would pass on zero gradients";
}

// ---- every discrete kernel against LibTorch, one op at a time --------------------------------

constexpr int kB = 5, kObs = 3, kN = 4;

Value MakeValue(ValueType type, int rows, int cols) {
  Value v;
  v.type = type;
  v.data = Matrix(rows, cols);
  v.grad = Matrix(rows, cols);
  return v;
}

torch::Tensor Leaf(const Matrix& m) {
  return ToTorch(m.data(), {m.rows(), m.cols()}).requires_grad_(true);
}

void Randomize(Matrix& m, Rng& rng, double scale = 1.5) {
  for (size_t i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(scale * rng.Normal());
}

torch::Tensor Indices(const Value& action) {
  std::vector<int64_t> index;
  for (size_t i = 0; i < action.data.size(); ++i) index.push_back(action.data.data()[i]);
  return torch::tensor(index, torch::kInt64);
}

// Runs `op`'s discrete kernel forward on operands, compares the value with `expected`, then
// backward under a random adjoint, comparing each (our gradient, torch leaf) pair.
void RunAndCompare(Op op, std::vector<Value>& operands, std::vector<int> nodes, Value& out,
                   const NetworkBinding& networks, std::vector<bool> needs,
                   std::vector<float>* param_grad, const torch::Tensor& expected,
                   const std::vector<std::pair<const float*, torch::Tensor>>& leaves, Rng& rng) {
  SCOPED_TRACE(std::string(Info(op).name));
  std::vector<Value*> in;
  for (Value& v : operands) in.push_back(&v);
  bool need[4] = {false, false, false, false};
  for (size_t k = 0; k < needs.size(); ++k) need[k] = needs[k];
  OpContext context{out,
                    in,
                    nodes,
                    networks,
                    std::span<const bool>(need, operands.size()),
                    param_grad ? param_grad->data() : nullptr};
  const OpKernel& kernel = Kernel(op, ActionSpace::kDiscrete);
  ASSERT_EQ(&kernel, DiscreteKernel(op));
  kernel.forward(context);
  ExpectClose(out.data.data(), expected, kTolerance, "value");
  Randomize(out.grad, rng, 1.0);
  const torch::Tensor objective =
      (expected.reshape({-1}) * ToTorch(out.grad.data(), {static_cast<int64_t>(out.grad.size())}))
          .sum();
  if (objective.requires_grad()) objective.backward();  // a sample has no gradient
  kernel.backward(context);
  for (size_t k = 0; k < leaves.size(); ++k) {
    const torch::Tensor& leaf = leaves[k].second;
    ExpectClose(leaves[k].first, leaf.grad().defined() ? leaf.grad() : torch::zeros_like(leaf),
                kTolerance, "gradient " + std::to_string(k));
  }
}

const std::vector<Op> kDiscreteKernelOps = {Op::kActionDist, Op::kQValue,  Op::kSample,
                                            Op::kLogProb,    Op::kQValues, Op::kLogProbs,
                                            Op::kProbs};

TEST(DiscreteKernelTest, EveryDiscreteKernelIsChecked) {
  for (const OpInfo& info : AllOps()) {
    const bool checked = std::find(kDiscreteKernelOps.begin(), kDiscreteKernelOps.end(), info.op) !=
                         kDiscreteKernelOps.end();
    EXPECT_EQ(DiscreteKernel(info.op) != nullptr, checked) << info.name;
  }
  for (Op op : OperationOps(ActionSpace::kDiscrete)) {
    const bool shared =
        std::find(OperationOps().begin(), OperationOps().end(), op) != OperationOps().end();
    EXPECT_TRUE(shared || DiscreteKernel(op) != nullptr) << Info(op).name;
  }
}

TEST(DiscreteKernelTest, NetworkOpsMatchLibTorch) {
  torch::set_num_threads(1);
  Rng rng(41);
  const ActionSpace space = ActionSpace::kDiscrete;
  const Mlp policy(PolicyShape(space, kObs, kN, {8})), critic(CriticShape(space, kObs, kN, {8}));
  std::vector<float> pp(policy.parameter_count()), cp(critic.parameter_count());
  policy.Initialize(pp.data(), rng);
  critic.Initialize(cp.data(), rng);
  const NetworkBinding networks{
      &policy, &critic, pp.data(), {cp.data(), nullptr, nullptr, nullptr}};
  const auto net = [](const std::vector<float>& v) {
    return ToTorch(v.data(), {static_cast<int64_t>(v.size())}).requires_grad_(true);
  };
  const ValueType state_type = ValueType::Tensor(Shape::kBatchState);
  {  // action_dist: log_softmax of the logits
    std::vector<Value> in;
    in.push_back(MakeValue(ValueType::PolicyNetwork(space), 0, 0));
    in.push_back(MakeValue(state_type, kB, kObs));
    Randomize(in[1].data, rng);
    Value out = MakeValue(ValueType::Distribution(space), kB, kN);
    out.workspace = std::make_unique<MlpWorkspace>(policy, kB);
    out.d_net_out = Matrix(kB, kN);
    std::vector<float> grad(pp.size(), 0.0f);
    const torch::Tensor params = net(pp), state = Leaf(in[1].data);
    const torch::Tensor expected = torch::log_softmax(Net(policy, params, state), 1);
    RunAndCompare(Op::kActionDist, in, {0, -1}, out, networks, {false, true}, &grad, expected,
                  {{grad.data(), params}, {in[1].grad.data(), state}}, rng);
  }
  for (Op op : {Op::kQValue, Op::kQValues}) {  // the critic on the state
    std::vector<Value> in;
    in.push_back(MakeValue(ValueType::CriticNetwork(space), 0, 0));
    in.push_back(MakeValue(state_type, kB, kObs));
    Randomize(in[1].data, rng);
    if (op == Op::kQValue) {
      in.push_back(MakeValue(ValueType::Action(space), kB, 1));
      for (int i = 0; i < kB; ++i) in[2].data.data()[i] = static_cast<float>(rng.UniformInt(kN));
    }
    Value out = op == Op::kQValue ? MakeValue(ValueType::Tensor(Shape::kBatch), kB, 1)
                                  : MakeValue(ValueType::Tensor(Shape::kBatchActions), kB, kN);
    out.workspace = std::make_unique<MlpWorkspace>(critic, kB);
    out.d_net_out = Matrix(kB, kN);
    std::vector<float> grad(cp.size(), 0.0f);
    const torch::Tensor params = net(cp), state = Leaf(in[1].data);
    torch::Tensor expected = Net(critic, params, state);
    if (op == Op::kQValue) expected = expected.gather(1, Indices(in[2]).unsqueeze(1)).squeeze(1);
    std::vector<int> nodes = {static_cast<int>(Op::kQ1), -1};
    std::vector<bool> needs = {false, true};
    if (op == Op::kQValue) {
      nodes.push_back(-1);
      needs.push_back(false);
    }
    RunAndCompare(op, in, nodes, out, networks, needs, &grad, expected,
                  {{grad.data(), params}, {in[1].grad.data(), state}}, rng);
  }
}

TEST(DiscreteKernelTest, DistributionOpsMatchLibTorch) {
  torch::set_num_threads(1);
  Rng rng(42);
  const ActionSpace space = ActionSpace::kDiscrete;
  const NetworkBinding networks;
  auto distribution = [&] {
    Value dist = MakeValue(ValueType::Distribution(space), kB, kN);
    Matrix logits(kB, kN);
    Randomize(logits, rng, 2.0);
    CategoricalLogSoftmax(logits.data(), kB, kN, dist.data.data());
    return dist;
  };
  for (Op op : {Op::kLogProb, Op::kLogProbs, Op::kProbs}) {
    std::vector<Value> in;
    in.push_back(distribution());
    const torch::Tensor log_pi = Leaf(in[0].data);
    torch::Tensor expected;
    Value out;
    if (op == Op::kLogProb) {
      in.push_back(MakeValue(ValueType::Action(space), kB, 1));
      for (int i = 0; i < kB; ++i) in[1].data.data()[i] = static_cast<float>(rng.UniformInt(kN));
      expected = log_pi.gather(1, Indices(in[1]).unsqueeze(1)).squeeze(1);
      out = MakeValue(ValueType::Tensor(Shape::kBatch), kB, 1);
    } else {
      expected = op == Op::kProbs ? log_pi.exp() : log_pi * 1.0;
      out = MakeValue(ValueType::Tensor(Shape::kBatchActions), kB, kN);
    }
    std::vector<int> nodes(in.size(), -1);
    std::vector<bool> needs(in.size(), false);
    needs[0] = true;
    RunAndCompare(op, in, nodes, out, networks, needs, nullptr, expected,
                  {{in[0].grad.data(), log_pi}}, rng);
  }
  {  // sample: the inverse CDF at Φ(ε), no gradient
    std::vector<Value> in;
    in.push_back(distribution());
    const torch::Tensor log_pi = Leaf(in[0].data);
    Value out = MakeValue(ValueType::Action(space), kB, 1);
    out.noise = Matrix(kB, 1);
    Randomize(out.noise, rng, 1.0);
    std::vector<float> u(kB);
    for (int i = 0; i < kB; ++i) u[i] = UniformFromNormal(out.noise.data()[i]);
    const torch::Tensor below = log_pi.exp().cumsum(1) <= ToTorch(u.data(), {kB, 1});
    const torch::Tensor expected = below.sum(1).clamp_max(kN - 1).to(torch::kFloat64);
    RunAndCompare(Op::kSample, in, {-1}, out, networks, {true}, nullptr, expected,
                  {{in[0].grad.data(), log_pi}}, rng);
  }
}

TEST(DiscreteOracleTest, DiscreteSacMatchesLibTorch) {
  CheckAgainstLibTorch("sac_discrete", 1, 11);
  CheckAgainstLibTorch("sac_discrete", 60, 12);
}

TEST(DiscreteOracleTest, DqnMatchesLibTorch) {
  CheckAgainstLibTorch("dqn", 1, 21);
  CheckAgainstLibTorch("dqn", 60, 22);
}

TEST(DiscreteOracleTest, DqnClippedAndDqnRegMatchLibTorch) {
  CheckAgainstLibTorch("dqn_clipped", 1, 31);
  CheckAgainstLibTorch("dqn_reg", 1, 32);
  CheckAgainstLibTorch("dqn_clipped", 60, 33);
}

}  // namespace
}  // namespace metapg
