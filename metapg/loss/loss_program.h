#pragma once

// Runs a loss graph forward and backward on the engine (reverse mode). Compiling takes the
// graph's canonical form (metapg/graph/canonical.h), allocates every buffer for one batch
// size, and works out which nodes each loss must differentiate. After that, Run allocates
// nothing.
//
// Gradient routing (DESIGN): L_π's gradient reaches the policy parameters only — through
// the critics into sampled actions, never into the critics' parameters; L_Q's gradient
// reaches the parameters of Q1 and Q2 (and of the on-policy value network v) only; the
// target critics receive nothing.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "metapg/graph/graph.h"
#include "metapg/loss/noise_source.h"
#include "metapg/loss/op_kernels.h"
#include "metapg/loss/value.h"
#include "metapg/nn/mlp.h"

namespace metapg {

// One minibatch, row-major: states and next states [batch, obs], actions [batch, action] (a
// discrete graph: [batch] action indices as floats),
// rewards [batch] (already multiplied by the reward scale), and dones [batch] (1 where the
// next state is terminal), which only a graph holding done_t reads and then requires.
// A graph holding the on-policy inputs also reads the rollout's columns for the same rows
// ([batch] each: logp_old_t, v_old_t, adv_t, ret_t) and the clip coefficient; it requires
// those it reads.
struct LossBatch {
  const float* states = nullptr;
  const float* next_states = nullptr;
  const float* actions = nullptr;
  const float* rewards = nullptr;
  float discount = 0.99f;
  const float* dones = nullptr;
  const float* log_probs_old = nullptr;
  const float* values_old = nullptr;
  const float* advantages = nullptr;
  const float* returns = nullptr;
  float clip_epsilon = 0.2f;
  // The batch is whole trajectories in time order (the rollout trainer's
  // rollout.trajectory_minibatches): [batch], nonzero at the last row of each segment (an
  // episode's end, or the end of a stream); cumsum and discounted_cumsum over [batch] values
  // restart after it. nullptr (the default): rows in no order, the scans run over the batch.
  const float* segment_ends = nullptr;
};

struct NetworkParams {
  const float* policy = nullptr;
  const float* q1 = nullptr;
  const float* q2 = nullptr;
  const float* qtarg1 = nullptr;
  const float* qtarg2 = nullptr;
  const float* value = nullptr;  // on-policy graphs only
};

// Gradient buffers, each the size of its network's parameters; Run overwrites them (value:
// only when the program has a value network).
struct ParamGrads {
  float* policy = nullptr;
  float* q1 = nullptr;
  float* q2 = nullptr;
  float* value = nullptr;
};

struct LossValues {
  float policy_loss = 0.0f;
  float critic_loss = 0.0f;
};

class LossProgram {
 public:
  // The networks have the shapes of nn/network_shapes.h for the graph's action space
  // (continuous: `policy` maps obs -> 2·action (loc, raw scale), `critic` obs + action -> 1;
  // discrete, dims.action = n actions: obs -> n logits, obs -> n values). Both must outlive
  // the program. The graph must be valid. `value` is the state-value network (obs -> 1) a
  // graph holding v applies; it must be given (and outlive the program) for such a graph.
  // `head` is the continuous policy's distribution (nn/policy_head.h): with kGaussian the
  // policy maps obs -> action (the mean) and the policy parameters and gradients given to Run
  // hold the log-std [action] after the network's.
  LossProgram(const Graph& graph, const Mlp& policy, const Mlp& critic, Dims dims,
              const Mlp* value = nullptr, PolicyHead head = PolicyHead::kTanhGaussian);

  LossValues Run(const LossBatch& batch, const NetworkParams& params, NoiseSource& noise,
                 const ParamGrads& grads);

  // The canonical graph this program runs.
  const Graph& graph() const { return graph_; }
  // Whether the graph reads done_t, so that Run needs LossBatch::dones.
  bool reads_done() const { return done_index_ >= 0; }
  // Whether each loss reaches the parameters it trains at all (a structural check: the
  // values of the gradient can still be zero).
  bool policy_loss_reaches_policy() const { return reaches_[0]; }
  bool critic_loss_reaches_critics() const { return reaches_[1]; }
  // Whether L_Q reaches the value network's parameters (on-policy graphs).
  bool critic_loss_reaches_value() const { return reaches_value_; }
  // The value of node i of graph() after the last Run (tests and diagnostics).
  const Value& value(int i) const { return values_[i]; }

 private:
  // Runs one pass's reverse sweep; written[b] says whether gradient buffer b (policy, Q1,
  // Q2, v) already holds this Run's values, and is updated.
  void Backward(int pass, const ParamGrads& grads, bool written[4]);

  Graph graph_;
  const Mlp& policy_;
  const Mlp& critic_;
  Dims dims_;
  std::vector<Value> values_;
  std::vector<const OpKernel*> kernels_;               // per node, for the graph's action space
  std::vector<std::vector<Value*>> operands_;          // per node
  std::vector<uint64_t> sample_keys_;                  // per node (samples only)
  std::vector<bool> needs_[2];                         // per pass: node takes an adjoint
  std::vector<std::array<bool, 4>> operand_needs_[2];  // per pass, node and operand slot
  std::vector<int> grad_buffer_[2];  // per pass and node: the gradient buffer it writes, or -1
  bool reaches_[2] = {false, false};
  bool reaches_value_ = false;
  const Mlp* value_ = nullptr;
  int num_inputs_ = kNumInputs;          // of graph_
  int done_index_ = -1;                  // the done_t node of graph_, or -1
  size_t policy_params_ = 0;             // floats of the policy's parameter and gradient buffers
  const float* segment_ends_ = nullptr;  // of the Run in progress
  NetworkBinding binding_;
};

}  // namespace metapg
