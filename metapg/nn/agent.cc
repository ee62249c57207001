#include "metapg/nn/agent.h"

#include <utility>

#include "metapg/core/check.h"
#include "metapg/nn/categorical.h"
#include "metapg/nn/gaussian.h"
#include "metapg/nn/network_shapes.h"
#include "metapg/nn/tanh_gaussian.h"

namespace metapg {
namespace {

Matrix FlatBuffer(size_t n) { return Matrix(1, static_cast<int>(n)); }

MlpShape WithActivation(MlpShape shape, Activation activation) {
  shape.activation = activation;
  return shape;
}

// CleanRL's layer_init gains (ppo.py): √2 inside, 0.01 on the policy's output, 1 on values'.
constexpr double kHiddenGain = 1.4142135623730951;
constexpr double kPolicyOutputGain = 0.01;
constexpr double kValueOutputGain = 1.0;

}  // namespace

ActorWorkspace::ActorWorkspace(const Agent& agent, int max_batch)
    : mlp_(agent.policy(), max_batch),
      critic_(agent.critic(), agent.action_space() == ActionSpace::kDiscrete ? max_batch : 0),
      loc_(max_batch, agent.action_dim()),
      scale_(max_batch, agent.action_dim()),
      uniform_(max_batch, 1),
      obs_(max_batch, agent.obs_dim()) {}

Agent::Agent(int obs_dim, int action_dim, const AgentOptions& options, Rng& rng, ActionSpace space)
    : obs_dim_(obs_dim),
      action_dim_(action_dim),
      space_(space),
      options_(options),
      policy_(WithActivation(
          PolicyShape(space, obs_dim, action_dim, options.hidden, options.policy_head),
          options.activation)),
      critic_(WithActivation(CriticShape(space, obs_dim, action_dim, options.hidden),
                             options.activation)),
      value_(MlpShape{obs_dim, options.hidden, 1, options.activation}),
      params_{FlatBuffer(policy_.parameter_count() +
                         PolicyExtraParams(space, action_dim, options.policy_head)),
              FlatBuffer(critic_.parameter_count()),
              FlatBuffer(critic_.parameter_count()),
              FlatBuffer(critic_.parameter_count()),
              FlatBuffer(critic_.parameter_count()),
              FlatBuffer(options.value_network ? value_.parameter_count() : 0)},
      grads_{FlatBuffer(params_[0].size()), FlatBuffer(critic_.parameter_count()),
             FlatBuffer(critic_.parameter_count()),
             FlatBuffer(options.value_network ? value_.parameter_count() : 0)},
      policy_adam_(params_[0].size(), options.policy_adam),
      q1_adam_(critic_.parameter_count(), options.critic_adam),
      q2_adam_(critic_.parameter_count(), options.critic_adam),
      value_adam_(options.value_network ? value_.parameter_count() : 0, options.critic_adam) {
  METAPG_CHECK(options.tau >= 0.0f && options.tau <= 1.0f) << "tau " << options.tau;
  METAPG_CHECK(options.target_period >= 1) << "target_period " << options.target_period;
  METAPG_CHECK(!options.act_on_critic || space == ActionSpace::kDiscrete)
      << "acting on the critic needs discrete actions";
  if (options.orthogonal_init) {
    policy_.InitializeOrthogonal(params_[0].data(), rng, kHiddenGain, kPolicyOutputGain);
    critic_.InitializeOrthogonal(params_[1].data(), rng, kHiddenGain, kValueOutputGain);
    critic_.InitializeOrthogonal(params_[2].data(), rng, kHiddenGain, kValueOutputGain);
    if (options.value_network) {
      value_.InitializeOrthogonal(params_[5].data(), rng, kHiddenGain, kValueOutputGain);
    }
  } else {
    policy_.Initialize(params_[0].data(), rng);
    critic_.Initialize(params_[1].data(), rng);
    critic_.Initialize(params_[2].data(), rng);
    if (options.value_network) value_.Initialize(params_[5].data(), rng);
  }
  params_[3] = params_[1];
  params_[4] = params_[2];
}

std::span<const float> Agent::parameters(Network network) const {
  const Matrix& m = params_[static_cast<int>(network)];
  return {m.data(), m.size()};
}

std::span<float> Agent::mutable_parameters(Network network) {
  bf16_stale_ = bf16_enabled_;
  Matrix& m = params_[static_cast<int>(network)];
  return {m.data(), m.size()};
}

void Agent::EnableBf16Copies() {
  for (int i = 0; i < 6; ++i) bf16_params_[i].resize(params_[i].size());
  bf16_enabled_ = true;
  bf16_stale_ = true;
  SyncBf16Copies();
}

std::span<const Bf16> Agent::bf16_parameters(Network network) const {
  const std::vector<Bf16>& copy = bf16_params_[static_cast<int>(network)];
  return {copy.data(), copy.size()};
}

void Agent::SyncBf16Copies() {
  if (!bf16_stale_) return;
  for (int i = 0; i < 6; ++i) ToBf16(params_[i].data(), params_[i].size(), bf16_params_[i].data());
  bf16_stale_ = false;
}

std::span<float> Agent::gradients(Network network) {
  METAPG_CHECK(network != Network::kQTarget1 && network != Network::kQTarget2)
      << "target critics have no gradient buffer";
  const int i = network == Network::kValue ? 3 : static_cast<int>(network);
  return {grads_[i].data(), grads_[i].size()};
}

bool Agent::ApplyGradients() {
  // the bf16 copies (null when not kept) are written in the same passes as the parameters.
  auto copy = [&](int i) { return bf16_enabled_ ? bf16_params_[i].data() : nullptr; };
  bool finite =
      policy_adam_.Step(params_[0].data(), grads_[0].data(), nullptr, 0.0f, copy(0), nullptr);
  if (++updates_ % options_.target_period == 0) {
    // each critic's target follows it in the same pass as its Adam step.
    finite = q1_adam_.Step(params_[1].data(), grads_[1].data(), params_[3].data(), options_.tau,
                           copy(1), copy(3)) &&
             finite;
    finite = q2_adam_.Step(params_[2].data(), grads_[2].data(), params_[4].data(), options_.tau,
                           copy(2), copy(4)) &&
             finite;
  } else {
    finite = q1_adam_.Step(params_[1].data(), grads_[1].data(), nullptr, 0.0f, copy(1), nullptr) &&
             finite;
    finite = q2_adam_.Step(params_[2].data(), grads_[2].data(), nullptr, 0.0f, copy(2), nullptr) &&
             finite;
  }
  if (options_.value_network) {
    finite =
        value_adam_.Step(params_[5].data(), grads_[3].data(), nullptr, 0.0f, copy(5), nullptr) &&
        finite;
  }
  return finite;
}

void Agent::SetLearningRate(float learning_rate) {
  for (Adam* adam : {&policy_adam_, &q1_adam_, &q2_adam_, &value_adam_}) {
    adam->set_learning_rate(learning_rate);
  }
}

int Agent::action_floats() const { return ActionFloats(space_, action_dim_); }

int Agent::policy_extra_params() const {
  return PolicyExtraParams(space_, action_dim_, options_.policy_head);
}

void Agent::SetObservationNormalization(ObservationNormalization normalization) {
  METAPG_CHECK(!normalization.enabled() ||
               (static_cast<int>(normalization.mean.size()) == obs_dim_ &&
                normalization.var.size() == normalization.mean.size()))
      << "observation normalization of " << normalization.mean.size() << " dims, obs_dim "
      << obs_dim_;
  obs_norm_ = std::move(normalization);
}

void Agent::RunPolicyHead(const float* obs, int batch, ActorWorkspace& ws) const {
  METAPG_CHECK(batch >= 0 && batch <= ws.max_batch())
      << "batch " << batch << " over the workspace's " << ws.max_batch();
  if (obs_norm_.enabled()) {
    NormalizeObservations(obs_norm_, obs, batch, ws.obs_.data());
    obs = ws.obs_.data();
  }
  MlpForward(policy_, params_[0].data(), obs, batch, ws.mlp_);
  if (space_ == ActionSpace::kDiscrete) {
    CategoricalLogSoftmax(ws.mlp_.output(), batch, action_dim_, ws.loc_.data());
    return;
  }
  if (options_.policy_head == PolicyHead::kGaussian) {
    GaussianHeadForward(ws.mlp_.output(), params_[0].data() + policy_.parameter_count(), batch,
                        action_dim_, ws.loc_.data(), ws.scale_.data());
    return;
  }
  PolicyHeadForward(ws.mlp_.output(), batch, action_dim_, ws.loc_.data(), ws.scale_.data());
}

void Agent::Act(const float* obs, int batch, ActorWorkspace& ws, float* actions) const {
  if (options_.act_on_critic) {
    ActGreedyOnCritic(obs, batch, ws, actions);
    return;
  }
  RunPolicyHead(obs, batch, ws);
  if (space_ == ActionSpace::kDiscrete) {
    CategoricalMode(ws.loc_.data(), batch, action_dim_, actions);
    return;
  }
  if (options_.policy_head == PolicyHead::kGaussian) {
    ClipToActionBounds(ws.loc_.data(), batch * action_dim_, actions);
    return;
  }
  TanhGaussianMode(ws.loc_.data(), batch * action_dim_, actions);
}

void Agent::SampleAction(const float* obs, int batch, const float* noise, ActorWorkspace& ws,
                         float* actions) const {
  RunPolicyHead(obs, batch, ws);
  if (space_ == ActionSpace::kDiscrete) {
    for (int i = 0; i < batch; ++i) ws.uniform_.data()[i] = UniformFromNormal(noise[i]);
    CategoricalSample(ws.loc_.data(), ws.uniform_.data(), batch, action_dim_, actions);
    return;
  }
  if (options_.policy_head == PolicyHead::kGaussian) {
    GaussianSample(ws.loc_.data(), ws.scale_.data(), noise, batch * action_dim_, actions);
    ClipToActionBounds(actions, batch * action_dim_, actions);
    return;
  }
  TanhGaussianSample(ws.loc_.data(), ws.scale_.data(), noise, batch * action_dim_, actions);
}

void Agent::ActGreedyOnCritic(const float* obs, int batch, ActorWorkspace& ws,
                              float* actions) const {
  METAPG_CHECK(space_ == ActionSpace::kDiscrete) << "greedy acting on Q1 needs discrete actions";
  METAPG_CHECK(batch >= 0 && batch <= ws.max_batch()) << "batch " << batch;
  MlpForward(critic_, params_[1].data(), obs, batch, ws.critic_);
  CategoricalMode(ws.critic_.output(), batch, action_dim_, actions);
}

}  // namespace metapg
