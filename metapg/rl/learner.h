#pragma once

// One SAC-style gradient update driven by a loss graph: the graph's two losses (compiled once
// by metapg/loss at the learner's batch size) give the gradients, the Agent applies them
// (Adam, then Polyak). Divergence guards (DESIGN: "a blow-up is a result, not an error"): a
// non-finite loss or gradient stops the update before any parameter changes; a non-finite
// parameter after the step is reported too. Update allocates nothing after construction.

#include <cstdint>
#include <memory>
#include <string_view>

#include "metapg/graph/graph.h"
#include "metapg/loss/loss_program.h"
#include "metapg/loss/noise_source.h"
#include "metapg/nn/agent.h"
#include "metapg/tensor/matrix.h"
#include "metapg/tensor/precision.h"
#include "metapg/tensor/product_engine.h"

namespace metapg {

struct LearnerOptions {
  int batch = 64;             // App. F: 64 (Cartpole, Pendulum), 128 (Walker)
  float discount = 0.99f;     // γ
  float reward_scale = 5.0f;  // App. F; multiplies r_t where the graph reads it
  AgentOptions agent;
  // How the update's wide matrix products run (metapg/tensor/precision.h); acting,
  // evaluation and the functional hash are float32 whatever this says.
  Precision precision = Precision::kF32;
  // bf16 only: the agent keeps its parameters' bf16 copies, written by the optimizer, and the
  // engine reads the weights from there instead of converting them each update (the same bits;
  // false is the converting path, for tests and benchmarks).
  bool bf16_parameter_copies = true;
  // Clips the gradients of every trained network together to this global L2 norm before the
  // step (torch.nn.utils.clip_grad_norm_, as CleanRL's PPO); 0 does not clip (the paper).
  float max_grad_norm = 0.0f;
  // ε, the input eps of on-policy graphs (PPO's clip coefficient).
  float clip_epsilon = 0.2f;
};

// The rollout's columns an on-policy graph reads for the minibatch's rows ([batch] each).
struct RolloutColumns {
  const float* log_probs_old = nullptr;
  const float* values_old = nullptr;
  const float* advantages = nullptr;
  const float* returns = nullptr;
  // LossBatch::segment_ends: set when the minibatch is trajectories in time order.
  const float* segment_ends = nullptr;
};

struct UpdateResult {
  float policy_loss = 0.0f;
  float critic_loss = 0.0f;
  // L2 norms of the gradients this update computed, before any clipping (paper Fig. 4 tracks
  // the actor's); the critic norm is over Q1 and Q2 (and v) together.
  float policy_grad_norm = 0.0f;
  float critic_grad_norm = 0.0f;
  bool diverged = false;
  // Which check failed, e.g. "policy loss is not finite", "Q1 gradient is not finite",
  // "Q2 parameter is not finite"; empty unless diverged. Points to static storage.
  std::string_view reason;
};

class Learner {
 public:
  // Initializes the agent from rng (Agent's order) for the graph's action space and compiles
  // the graph; action_dim is the networks' action axis (the number of actions for a discrete
  // graph). Throws GraphError for an invalid graph, InputError for a precision this CPU
  // cannot run.
  Learner(const Graph& graph, int obs_dim, int action_dim, const LearnerOptions& options, Rng& rng);

  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;

  // One update on a minibatch of options().batch transitions, row-major: states and
  // next_states [batch, obs], actions [batch, action] (discrete: [batch] indices), rewards
  // [batch] (unscaled), dones
  // [batch] (1 where the next state is terminal; required when the graph reads done_t,
  // ignored otherwise). On a
  // non-finite loss or gradient the parameters are left as they were and the result says
  // diverged; on a non-finite parameter after the step they are left as stepped. Runs with
  // denormals flushed to zero (FTZ/DAZ, restored on return): see learner.cc.
  // An on-policy graph also reads `rollout` (the agent then has a value network).
  UpdateResult Update(const float* states, const float* actions, const float* rewards,
                      const float* next_states, NoiseSource& noise, const float* dones = nullptr,
                      const RolloutColumns& rollout = {});

  // The learning rate of the next updates (the rollout trainer's annealing).
  void SetLearningRate(float learning_rate) { agent_.SetLearningRate(learning_rate); }

  Agent& agent() { return agent_; }
  const Agent& agent() const { return agent_; }
  // The compiled graph, with every node's value from the last Update (tests, diagnostics).
  const LossProgram& program() const { return program_; }
  const LearnerOptions& options() const { return options_; }
  // Updates whose gradients were applied.
  int64_t updates() const { return updates_; }
  // The update's matrix engine, or null for float32 (tests: its primitives).
  const ProductEngine* product_engine() const { return engine_.get(); }

 private:
  NetworkParams Params() const;
  // Makes the product engine's primitives before the first Update (reduced precisions).
  void PrimeProductEngine(int obs_dim, int action_dim);

  LearnerOptions options_;
  Agent agent_;  // before program_: the program keeps references to the agent's networks
  LossProgram program_;
  Matrix scaled_rewards_;
  std::unique_ptr<ProductEngine> engine_;  // null for float32: plain dnnl_sgemm
  int64_t updates_ = 0;
};

}  // namespace metapg
