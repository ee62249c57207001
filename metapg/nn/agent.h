#pragma once

// The SAC agent's state: a tanh-Gaussian policy, two online critics and their two targets,
// each on one flat parameter buffer, with gradient buffers and one Adam per trained network.
// ApplyGradients follows ACME's update order (FACTS §5): Adam on the policy and both
// critics from gradients computed on the old parameters, then the Polyak update of each
// target towards the NEW online critic.
//
// Acting (Act, SampleAction) reads the policy only, through a caller-owned ActorWorkspace,
// so several threads may act with one agent while nobody trains it; neither allocates.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "metapg/core/action_space.h"
#include "metapg/core/rng.h"
#include "metapg/nn/adam.h"
#include "metapg/nn/mlp.h"
#include "metapg/nn/observation_normalization.h"
#include "metapg/nn/policy_head.h"
#include "metapg/tensor/matrix.h"

namespace metapg {

struct AgentOptions {
  std::vector<int> hidden = {256, 256};  // App. F: MLP(256, 256) for actor and critics
  AdamOptions policy_adam;
  AdamOptions critic_adam;
  float tau = 0.005f;
  // Updates between two target updates: 1 moves the targets by tau every update (the paper's
  // SAC); with tau 1 and 100 the targets are copies refreshed every 100 updates (Co-Reyes'
  // DQN; FACTS §10.C).
  int target_period = 1;
  // Discrete only: Act is greedy on Q1, not the policy's mode (DQN's evaluation; its training
  // acts ε-greedily on Q1, metapg/rl/epsilon_greedy.h).
  bool act_on_critic = false;
  // The rollout trainer's networks (CleanRL's PPO): a state-value network v (obs -> hidden
  // -> 1, trained with the critics by L_Q, Adam as critic_adam), tanh hidden layers, and
  // orthogonal initialization (gain √2 for hidden layers; output layers 0.01 for the policy,
  // 1 for the critics and v). The defaults are the paper's SAC networks, which have no v.
  bool value_network = false;
  Activation activation = Activation::kRelu;
  bool orthogonal_init = false;
  // Continuous only: the tanh-Gaussian of the paper, or CleanRL ppo_continuous_action.py's
  // Gaussian with a state-independent log-std (gaussian.h), which the policy's flat buffer
  // holds after the network's parameters (initialized to 0; Adam and gradient clipping treat
  // it as one more policy parameter).
  PolicyHead policy_head = PolicyHead::kTanhGaussian;
};

// The parameter buffers, in the order of the graph's network inputs (v, an on-policy input,
// last; empty unless AgentOptions::value_network).
enum class Network { kPolicy, kQ1, kQ2, kQTarget1, kQTarget2, kValue };

class Agent;

// Scratch for acting on up to max_batch observations: the policy's activations and the
// head's loc and scale (discrete: log-probabilities), and Q1's activations for greedy acting.
class ActorWorkspace {
 public:
  ActorWorkspace(const Agent& agent, int max_batch);
  int max_batch() const { return mlp_.max_batch(); }

 private:
  friend class Agent;
  MlpWorkspace mlp_;
  MlpWorkspace critic_;
  Matrix loc_;
  Matrix scale_;
  Matrix uniform_;
  Matrix obs_;  // normalized observations (Agent::SetObservationNormalization)
};

class Agent {
 public:
  // Continuous: policy obs -> hidden -> 2·action (loc, raw scale); critics obs + action ->
  // hidden -> 1. Discrete (action_dim = the number of actions n): policy obs -> hidden -> n
  // logits; critics obs -> hidden -> n values (network_shapes.h). Initializes policy, Q1, Q2
  // in that order from rng (Mlp::Initialize), then v when there is one; the targets start as
  // copies of the online critics (ACME).
  Agent(int obs_dim, int action_dim, const AgentOptions& options, Rng& rng,
        ActionSpace space = ActionSpace::kContinuous);

  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  int obs_dim() const { return obs_dim_; }
  // The width of the networks' action axis: action dims, or the number of actions.
  int action_dim() const { return action_dim_; }
  ActionSpace action_space() const { return space_; }
  // Floats per row of the action buffers Act and SampleAction write: action_dim, or 1 (an
  // index) for a discrete agent.
  int action_floats() const;
  const AgentOptions& options() const { return options_; }
  const Mlp& policy() const { return policy_; }
  const Mlp& critic() const { return critic_; }
  // The state-value network (its parameters are empty unless options().value_network).
  const Mlp& value() const { return value_; }
  bool has_value_network() const { return options_.value_network; }
  PolicyHead policy_head() const { return options_.policy_head; }
  // Floats of the policy's flat buffer after the network's (the Gaussian's log-std).
  int policy_extra_params() const;

  // From now on Act and SampleAction normalize the observations they are given with these
  // fixed statistics first (the rollout trainer's, frozen at the end of training); an empty
  // normalization (the default) leaves them as they are.
  void SetObservationNormalization(ObservationNormalization normalization);
  const ObservationNormalization& observation_normalization() const { return obs_norm_; }

  // The agent's buffers, stable for its lifetime. (metapg/loss's NetworkParams and
  // ParamGrads are built from these in metapg/rl: nn sits below loss and cannot name them.)
  std::span<const float> parameters(Network network) const;
  // For tests, checkpoints and tools; training changes them only through ApplyGradients.
  // The bf16 copies count as stale from here until the next SyncBf16Copies.
  std::span<float> mutable_parameters(Network network);
  // Gradient buffers of the policy, Q1, Q2 and v; the targets have none (throws for them).
  std::span<float> gradients(Network network);

  // From now on the agent keeps a bf16 copy of every network's parameters (ToBf16Parts'
  // rounding): ApplyGradients writes it in the pass that updates the parameters, so that a
  // bf16 product engine reads the weights from there instead of converting them every update.
  void EnableBf16Copies();
  bool has_bf16_copies() const { return bf16_enabled_; }
  // The bf16 copy of a network's parameters (empty until EnableBf16Copies), stable for the
  // agent's lifetime. Current after every ApplyGradients and SyncBf16Copies.
  std::span<const Bf16> bf16_parameters(Network network) const;
  // Re-rounds the copies if mutable_parameters has given out write access since they were
  // last current (a learner calls it before each update).
  void SyncBf16Copies();

  // Adam on the policy, Q1 and Q2 (and v) from the gradient buffers, then the Polyak update
  // of both targets with the new online parameters. Returns whether every trained parameter
  // is finite after the step.
  bool ApplyGradients();
  // The learning rate of every Adam from the next ApplyGradients on (annealing schedules).
  void SetLearningRate(float learning_rate);

  // Deterministic evaluation action for obs [batch, obs_dim] -> actions [batch,
  // action_floats()]; batch <= ws.max_batch(). Continuous: tanh(loc) (ACME's mode()), or
  // for the Gaussian head the mean clipped to [-1, 1] (CleanRL's ClipAction);
  // discrete: the most probable action, or with options().act_on_critic the greedy one on Q1.
  void Act(const float* obs, int batch, ActorWorkspace& ws, float* actions) const;
  // Training / warm-up action with ε [batch, action_floats()] ~ N(0, 1) from the caller.
  // Continuous: tanh(loc + scale·ε) (Gaussian head: loc + scale·ε clipped to [-1, 1]);
  // discrete: the categorical sample at the uniform Φ(ε).
  void SampleAction(const float* obs, int batch, const float* noise, ActorWorkspace& ws,
                    float* actions) const;
  // Discrete only: the action of largest Q1(s, ·) per row (greedy acting on the critic, as
  // DQN's ε-greedy acting and evaluation do).
  void ActGreedyOnCritic(const float* obs, int batch, ActorWorkspace& ws, float* actions) const;

 private:
  // Runs the policy network and head on obs into ws.loc_ and ws.scale_.
  void RunPolicyHead(const float* obs, int batch, ActorWorkspace& ws) const;

  int obs_dim_;
  int action_dim_;
  ActionSpace space_;
  AgentOptions options_;
  Mlp policy_;
  Mlp critic_;
  Mlp value_;
  Matrix params_[6];                  // indexed by Network, each 1 x parameter_count
  Matrix grads_[4];                   // policy, Q1, Q2, v
  std::vector<Bf16> bf16_params_[6];  // indexed by Network; empty unless bf16_enabled_
  bool bf16_enabled_ = false;
  bool bf16_stale_ = false;
  Adam policy_adam_;
  int64_t updates_ = 0;  // ApplyGradients calls, for target_period
  Adam q1_adam_;
  Adam q2_adam_;
  Adam value_adam_;
  ObservationNormalization obs_norm_;
};

}  // namespace metapg
