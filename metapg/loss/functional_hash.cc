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

  LossProgram program(graph, policy, critic, dims);
  if (!program.policy_loss_reaches_policy()) {
    return {false, "the policy loss does not depend on the policy's parameters", 0};
  }
  if (!program.critic_loss_reaches_critics()) {
    return {false, "the critic loss does not depend on the parameters of Q1 or Q2", 0};
  }
  std::vector<float> g_policy(policy.parameter_count()), g_q1(critic.parameter_count()),
      g_q2(critic.parameter_count());
  KeyedNoise noise(DeriveSeed({o.seed, HashString("noise")}));
  program.Run(
      {states.data(), next_states.data(), actions.data(), rewards.data(), 0.99f, dones.data()},
      {policy_params.data(), critic_params[0].data(), critic_params[1].data(),
       critic_params[2].data(), critic_params[3].data()},
      noise, {g_policy.data(), g_q1.data(), g_q2.data()});

  const float m_policy = MaxAbs(g_policy), m_q1 = MaxAbs(g_q1), m_q2 = MaxAbs(g_q2);
  if (std::isnan(m_policy)) return {false, "the policy gradient is not finite", 0};
  if (std::isnan(m_q1) || std::isnan(m_q2)) return {false, "the critic gradient is not finite", 0};
  if (m_policy == 0.0f) return {false, "the policy loss gives the policy a zero gradient", 0};
  if (m_q1 == 0.0f && m_q2 == 0.0f) {
    return {false, "the critic loss gives both critics a zero gradient", 0};
  }
  // the spaces hash apart whatever their gradients
  uint64_t h =
      HashString(discrete ? "metapg-functional-hash-v1-discrete" : "metapg-functional-hash-v1");
  h = MixBlock(h, g_policy, m_policy, o.relative_quantum);
  h = m_q1 > 0.0f ? MixBlock(h, g_q1, m_q1, o.relative_quantum) : Mix64(h ^ 1);
  h = m_q2 > 0.0f ? MixBlock(h, g_q2, m_q2, o.relative_quantum) : Mix64(h ^ 2);
  return {true, "", h};
}

}  // namespace metapg
