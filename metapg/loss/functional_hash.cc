#include "metapg/loss/functional_hash.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/loss/loss_program.h"
#include "metapg/nn/mlp.h"
#include "metapg/nn/network_shapes.h"
#include "metapg/tensor/gemm.h"

namespace metapg {
namespace {

// Mixes a block of gradients into the hash: its scale (rounded to 16 mantissa bits) and each
// element relative to it.
uint64_t MixBlock(uint64_t h, const std::vector<float>& g, float max_abs, double quantum) {
  uint32_t bits;
  std::memcpy(&bits, &max_abs, sizeof bits);
  bits = (bits + (1u << 6)) & ~((1u << 7) - 1);
  h = Mix64(h ^ bits);
  for (float x : g) {
    const auto q = static_cast<int64_t>(std::llround(x / max_abs / quantum));
    h = Mix64(h ^ static_cast<uint64_t>(q));
  }
  return h;
}

// Largest magnitude, or NaN when any element is not finite.
float MaxAbs(const std::vector<float>& g) {
  float m = 0.0f;
  for (float x : g) {
    if (!std::isfinite(x)) return NAN;
    m = std::max(m, std::fabs(x));
  }
  return m;
}

// The on-policy columns of the probe batch, read as one environment's rollout in time order
// whose episodes end where done_t is 1 (terminations) and after row 7 (a truncation):
// behaviour log-probabilities off the probe's policy (so that ratios leave PPO's clip range
// both ways), rollout values, and GAE(0.99, 0.95) advantages and returns over those ends.
struct OnPolicyProbe {
  std::vector<float> log_probs_old, values_old, advantages, returns;
};

OnPolicyProbe MakeOnPolicyProbe(int batch, const std::vector<float>& rewards,
                                const std::vector<float>& dones, Rng& rng) {
  constexpr int kTruncatedRow = 7;
  constexpr double kGamma = 0.99, kLambda = 0.95;
  OnPolicyProbe p;
  p.log_probs_old.resize(batch);
  p.values_old.resize(batch);
  p.advantages.resize(batch);
  p.returns.resize(batch);
  for (int i = 0; i < batch; ++i)
    p.log_probs_old[i] = static_cast<float>(-1.0 + 0.5 * rng.Normal());
  for (int i = 0; i < batch; ++i) p.values_old[i] = static_cast<float>(rng.Normal());
  std::vector<double> next_values(batch);  // V_old(s_t+1): the truncation's bootstrap too
  for (int i = 0; i < batch; ++i) next_values[i] = rng.Normal();
  double carry = 0.0;
  for (int i = batch - 1; i >= 0; --i) {
    const bool terminal = dones[i] != 0.0f;
    const bool episode_end = terminal || i == kTruncatedRow;
    const double delta = rewards[i] + (terminal ? 0.0 : kGamma * next_values[i]) - p.values_old[i];
    carry = delta + (episode_end ? 0.0 : kGamma * kLambda * carry);
    p.advantages[i] = static_cast<float>(carry);
    p.returns[i] = static_cast<float>(carry + p.values_old[i]);
  }
  return p;
}

}  // namespace

std::string FunctionalHash::hex() const {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

FunctionalHash ComputeFunctionalHash(const Graph& graph, const FunctionalHashOptions& o) {
  // one oneDNN thread: the hash must not depend on how many threads the caller runs
  UseOneThreadInThisThread();
  const ActionSpace space = graph.action_space();
  const bool discrete = space == ActionSpace::kDiscrete;
  const int action = discrete ? o.num_actions : o.action_dim;
  const Dims dims{o.batch, o.obs_dim, action};
  const Mlp policy(PolicyShape(space, o.obs_dim, action, {o.hidden, o.hidden}));
  const Mlp critic(CriticShape(space, o.obs_dim, action, {o.hidden, o.hidden}));
  Rng rng(DeriveSeed({o.seed, HashString("weights")}));
  std::vector<float> policy_params(policy.parameter_count());
  policy.Initialize(policy_params.data(), rng);
  std::vector<std::vector<float>> critic_params(4, std::vector<float>(critic.parameter_count()));
  for (auto& p : critic_params) critic.Initialize(p.data(), rng);

  Rng data_rng(DeriveSeed({o.seed, HashString("batch")}));
  auto fill = [&](size_t n, double scale) {
    std::vector<float> v(n);
    for (float& x : v) x = static_cast<float>(scale * data_rng.Normal());
    return v;
  };
  const std::vector<float> states = fill(o.batch * o.obs_dim, 1.0);
  const std::vector<float> next_states = fill(o.batch * o.obs_dim, 1.0);
  // the batch's actions: vectors in (−0.95, 0.95), or indices below the number of actions
  std::vector<float> actions(o.batch * ActionFloats(space, action));
  for (float& a : actions) {
    a = discrete ? static_cast<float>(data_rng.UniformInt(o.num_actions))
                 : static_cast<float>(data_rng.Uniform(-0.95, 0.95));
  }
  const std::vector<float> rewards = fill(o.batch, 1.0);
  // every third next state terminal, so that a graph reading done_t shows it. Drawn after the
  // rest (and drawing nothing), so the paper's graphs see the batch they always saw.
  std::vector<float> dones(o.batch);
  for (int i = 0; i < o.batch; ++i) dones[i] = i % 3 == 2 ? 1.0f : 0.0f;

  // An on-policy graph's probe is a rollout of one environment in time order (OnPolicyProbe):
  // drawn after the rest, only for graphs that hold the on-policy inputs.
  bool on_policy = false;  // any of them: a pruned graph may hold adv_t without v
  for (Op input : OnPolicyInputOps()) on_policy = on_policy || graph.input_index(input) >= 0;
  const Mlp value(MlpShape{o.obs_dim, {o.hidden, o.hidden}, 1});
  std::vector<float> value_params, g_value;
  OnPolicyProbe probe;
  if (on_policy) {
    value_params.resize(value.parameter_count());
    g_value.resize(value.parameter_count());
    value.Initialize(value_params.data(), rng);
    probe = MakeOnPolicyProbe(o.batch, rewards, dones, data_rng);
  }

  LossProgram program(graph, policy, critic, dims, on_policy ? &value : nullptr);
  if (!program.policy_loss_reaches_policy()) {
    return {false, "the policy loss does not depend on the policy's parameters", 0};
  }
  if (!program.critic_loss_reaches_critics()) {
    return {false,
            on_policy ? "the critic loss does not depend on the parameters of Q1, Q2 or v"
                      : "the critic loss does not depend on the parameters of Q1 or Q2",
            0};
  }
  std::vector<float> g_policy(policy.parameter_count()), g_q1(critic.parameter_count()),
      g_q2(critic.parameter_count());
  KeyedNoise noise(DeriveSeed({o.seed, HashString("noise")}));
  LossBatch batch{states.data(), next_states.data(), actions.data(), rewards.data(),
                  0.99f,         dones.data()};
  if (on_policy) {
    batch.log_probs_old = probe.log_probs_old.data();
    batch.values_old = probe.values_old.data();
    batch.advantages = probe.advantages.data();
    batch.returns = probe.returns.data();
  }
  program.Run(
      batch,
      {policy_params.data(), critic_params[0].data(), critic_params[1].data(),
       critic_params[2].data(), critic_params[3].data(), on_policy ? value_params.data() : nullptr},
      noise, {g_policy.data(), g_q1.data(), g_q2.data(), on_policy ? g_value.data() : nullptr});

  const float m_policy = MaxAbs(g_policy), m_q1 = MaxAbs(g_q1), m_q2 = MaxAbs(g_q2);
  const float m_value = on_policy ? MaxAbs(g_value) : 0.0f;
  if (std::isnan(m_policy)) return {false, "the policy gradient is not finite", 0};
  if (std::isnan(m_q1) || std::isnan(m_q2)) return {false, "the critic gradient is not finite", 0};
  if (std::isnan(m_value)) return {false, "the value network's gradient is not finite", 0};
  if (m_policy == 0.0f) return {false, "the policy loss gives the policy a zero gradient", 0};
  if (m_q1 == 0.0f && m_q2 == 0.0f && m_value == 0.0f) {
    return {false,
            on_policy ? "the critic loss gives both critics and v a zero gradient"
                      : "the critic loss gives both critics a zero gradient",
            0};
  }
  // the spaces (and the families) hash apart whatever their gradients
  uint64_t h =
      HashString(discrete ? "metapg-functional-hash-v1-discrete" : "metapg-functional-hash-v1");
  if (on_policy) h = Mix64(h ^ HashString("on-policy"));
  h = MixBlock(h, g_policy, m_policy, o.relative_quantum);
  h = m_q1 > 0.0f ? MixBlock(h, g_q1, m_q1, o.relative_quantum) : Mix64(h ^ 1);
  h = m_q2 > 0.0f ? MixBlock(h, g_q2, m_q2, o.relative_quantum) : Mix64(h ^ 2);
  if (on_policy)
    h = m_value > 0.0f ? MixBlock(h, g_value, m_value, o.relative_quantum) : Mix64(h ^ 3);
  return {true, "", h};
}

}  // namespace metapg
