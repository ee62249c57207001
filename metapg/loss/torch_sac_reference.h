#pragma once

// Test and benchmark only (links LibTorch): SAC's losses, App. D Eq. 8-9 with α = 1, written
// directly in LibTorch with ACME's tanh-Gaussian head, on the same flat parameter layout as
// metapg/nn. It is the oracle the interpreter is held to and the baseline it is timed
// against.

#include <torch/torch.h>

#include <cmath>
#include <vector>

#include "metapg/nn/mlp.h"
#include "metapg/nn/tanh_gaussian.h"

namespace metapg::torch_reference {

// An MLP whose parameters are one flat leaf tensor laid out as metapg::Mlp lays them out.
inline torch::Tensor MlpForward(const Mlp& mlp, const torch::Tensor& flat, torch::Tensor x) {
  for (int l = 0; l < mlp.num_layers(); ++l) {
    const int in = mlp.layer_input_dim(l), out = mlp.layer_output_dim(l);
    const auto w =
        flat.narrow(0, mlp.weight_offset(l), static_cast<int64_t>(in) * out).view({in, out});
    const auto b = flat.narrow(0, mlp.bias_offset(l), out);
    x = torch::addmm(b, x, w);
    if (l + 1 < mlp.num_layers()) {
      x = mlp.shape().activation == Activation::kTanh ? torch::tanh(x) : torch::relu(x);
    }
  }
  return x;
}

// log Φ(z), stable far into the lower tail.
inline torch::Tensor LogNormalCdf(const torch::Tensor& z) {
  return torch::log(0.5 * torch::erfc(-z / std::sqrt(2.0)));
}

// ACME's NormalTanhDistribution log-probability summed over the last axis (FACTS §5).
inline torch::Tensor TanhGaussianLogProb(const torch::Tensor& loc, const torch::Tensor& scale,
                                         const torch::Tensor& action) {
  const double clip = kLogProbClip;
  const double inverse_clip = std::atanh(clip);
  const auto inside_action = torch::clamp(action, -clip, clip);
  const auto u = torch::atanh(inside_action);
  const auto z = (u - loc) / scale;
  const auto normal = -0.5 * z * z - torch::log(scale) - 0.5 * std::log(2.0 * M_PI);
  const auto log_det = 2.0 * (std::log(2.0) - u - torch::softplus(-2.0 * u));
  const auto inside = normal - log_det;
  // the tail branches get a harmless argument where they are not selected: an underflowing
  // erfc there would give log(0) and a 0·inf NaN in the backward pass.
  const auto in_left = action <= -clip, in_right = action >= clip;
  const auto zero = torch::zeros_like(loc);
  const auto left = LogNormalCdf(torch::where(in_left, (-inverse_clip - loc) / scale, zero)) -
                    std::log(1.0 - clip);
  const auto right = LogNormalCdf(torch::where(in_right, -(inverse_clip - loc) / scale, zero)) -
                     std::log(1.0 - clip);
  auto result = torch::where(in_left, left, torch::where(in_right, right, inside));
  return result.sum(-1);
}

struct Distribution {
  torch::Tensor loc, scale;
};

inline Distribution PolicyDistribution(const Mlp& policy, const torch::Tensor& params,
                                       const torch::Tensor& state) {
  const auto out = MlpForward(policy, params, state);
  const int64_t a = out.size(1) / 2;
  return {out.narrow(1, 0, a), torch::softplus(out.narrow(1, a, a)) + kMinScale};
}

inline torch::Tensor QValue(const Mlp& critic, const torch::Tensor& params,
                            const torch::Tensor& state, const torch::Tensor& action) {
  return MlpForward(critic, params, torch::cat({state, action}, 1)).squeeze(1);
}

struct SacInputs {
  torch::Tensor policy, q1, q2, qtarg1, qtarg2;  // flat parameters (leaves for the trained ones)
  torch::Tensor states, next_states, actions, rewards;
  torch::Tensor noise, next_noise;  // ε for ã_t and ã_t+1
  double discount = 0.99;
  torch::Tensor dones;  // 1 where s_t+1 is terminal; undefined: a task without terminations
};

struct SacLosses {
  torch::Tensor policy_loss, critic_loss;
};

// Eq. 8 and Eq. 9 (summed over the two critics; the target behind a stop-gradient), with the
// bootstrap multiplied by (1 − done) when the inputs have dones.
inline SacLosses SacLossesOf(const Mlp& policy, const Mlp& critic, const SacInputs& in) {
  const Distribution pi = PolicyDistribution(policy, in.policy, in.states);
  const auto a_tilde = torch::tanh(pi.loc + pi.scale * in.noise);
  const auto log_pi = TanhGaussianLogProb(pi.loc, pi.scale, a_tilde);
  const auto min_q = torch::minimum(QValue(critic, in.q1, in.states, a_tilde),
                                    QValue(critic, in.q2, in.states, a_tilde));
  const auto policy_loss = (log_pi - min_q).mean();

  const Distribution next = PolicyDistribution(policy, in.policy, in.next_states);
  const auto next_a = torch::tanh(next.loc + next.scale * in.next_noise);
  const auto next_log_pi = TanhGaussianLogProb(next.loc, next.scale, next_a);
  const auto min_target = torch::minimum(QValue(critic, in.qtarg1, in.next_states, next_a),
                                         QValue(critic, in.qtarg2, in.next_states, next_a));
  auto bootstrap = min_target - next_log_pi;
  if (in.dones.defined()) bootstrap = (1 - in.dones) * bootstrap;  // sac_done
  const auto target = (in.rewards + in.discount * bootstrap).detach();
  const auto critic_loss = (target - QValue(critic, in.q1, in.states, in.actions)).pow(2).mean() +
                           (target - QValue(critic, in.q2, in.states, in.actions)).pow(2).mean();
  return {policy_loss, critic_loss};
}

}  // namespace metapg::torch_reference
