#include "metapg/loss/loss_program.h"

#include <cstring>
#include <utility>

#include "metapg/core/check.h"
#include "metapg/graph/canonical.h"
#include "metapg/nn/network_shapes.h"

namespace metapg {
namespace {

constexpr int kPolicyPass = 0;
constexpr int kCriticPass = 1;

bool IsDifferentiableEdge(Op op, int slot) {
  if (op == Op::kStopGradient) return false;
  if ((op == Op::kActionDist || op == Op::kQValue || op == Op::kQValues || op == Op::kStateValue) &&
      slot == 0) {
    return false;  // a network
  }
  return true;
}

bool IsTrainedCritic(int node) {
  return node == static_cast<int>(Op::kQ1) || node == static_cast<int>(Op::kQ2);
}

// Whether node i is where pass `pass` meets the parameters it trains.
bool IsSource(const Node& node, int pass) {
  if (pass == kPolicyPass) return node.op == Op::kActionDist;
  if (node.op == Op::kStateValue) return true;  // v is trained by L_Q
  return (node.op == Op::kQValue || node.op == Op::kQValues) && IsTrainedCritic(node.inputs[0]);
}

// The gradient buffer a critic-pass source writes: 1 Q1, 2 Q2, 3 v.
int CriticBuffer(const Node& node) {
  if (node.op == Op::kStateValue) return 3;
  return node.inputs[0] == static_cast<int>(Op::kQ1) ? 1 : 2;
}

}  // namespace

LossProgram::LossProgram(const Graph& graph, const Mlp& policy, const Mlp& critic, Dims dims,
                         const Mlp* value, PolicyHead head)
    : graph_(Canonicalize(graph)), policy_(policy), critic_(critic), dims_(dims), value_(value) {
  const ActionSpace space = graph_.action_space();
  METAPG_CHECK(policy.shape().input_dim == dims.obs &&
               policy.shape().output_dim == PolicyOutputDim(space, dims.action, head))
      << "policy network shape does not match obs " << dims.obs << ", action " << dims.action;
  METAPG_CHECK(critic.shape().input_dim == CriticInputDim(space, dims.obs, dims.action) &&
               critic.shape().output_dim == CriticOutputDim(space, dims.action))
      << "critic network shape does not match";
  policy_params_ = policy.parameter_count() + PolicyExtraParams(space, dims.action, head);
  const std::vector<ValueType> types = Validate(graph_);
  const int n = graph_.size();
  num_inputs_ = graph_.num_inputs();
  const int num_inputs = num_inputs_;
  done_index_ = graph_.input_index(Op::kDone);
  values_.resize(n);
  operands_.resize(n);
  const std::vector<uint64_t> structure = StructuralHashes(graph_);
  sample_keys_.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    const Node& node = graph_.node(i);
    Value& v = values_[i];
    v.type = types[i];
    if (v.type.is_tensor() || v.type.kind == ValueKind::kActionIndex) {
      v.data = Matrix(RowsOf(v.type.shape, dims), ColsOf(v.type.shape, dims));
      v.grad = Matrix(v.data.rows(), v.data.cols());
    } else if (v.type.kind == ValueKind::kDistribution) {
      v.data = Matrix(dims.batch, dims.action);
      v.grad = Matrix(dims.batch, dims.action);
      v.scale = Matrix(dims.batch, dims.action);
      v.d_scale = Matrix(dims.batch, dims.action);
    }
    if (node.op == Op::kActionDist) {
      v.workspace = std::make_unique<MlpWorkspace>(policy, dims.batch);
      v.d_net_out = Matrix(dims.batch, policy.shape().output_dim);
    } else if (node.op == Op::kQValue || node.op == Op::kQValues) {
      v.workspace = std::make_unique<MlpWorkspace>(critic, dims.batch);
      // continuous critics read concat(state, action) (net_input); discrete ones read the
      // state and build their output's adjoint per row (d_net_out)
      v.net_input = Matrix(dims.batch, critic.shape().input_dim);
      v.d_net_input = Matrix(dims.batch, critic.shape().input_dim);
      v.d_net_out = Matrix(dims.batch, critic.shape().output_dim);
    } else if (node.op == Op::kStateValue) {
      METAPG_CHECK(value != nullptr && value->shape().input_dim == dims.obs &&
                   value->shape().output_dim == 1)
          << "the graph applies v: the program needs a value network obs -> 1";
      v.workspace = std::make_unique<MlpWorkspace>(*value, dims.batch);
    } else if (node.op == Op::kSample) {
      // one ε per action element, or per row for a discrete index
      v.noise = Matrix(v.data.rows(), v.data.cols());
      sample_keys_[i] = structure[i];
    }
    for (int from : node.inputs) operands_[i].push_back(&values_[from]);
    kernels_.push_back(&Kernel(node.op, space, head));
  }

  const int outputs[2] = {graph_.policy_loss_index(), graph_.critic_loss_index()};
  for (int pass : {kPolicyPass, kCriticPass}) {
    std::vector<bool> depends(n, false), ancestor(n, false);
    for (int i = num_inputs; i < n; ++i) {
      const Node& node = graph_.node(i);
      bool d = IsSource(node, pass);
      for (size_t slot = 0; slot < node.inputs.size(); ++slot) {
        d = d || (IsDifferentiableEdge(node.op, slot) && depends[node.inputs[slot]]);
      }
      depends[i] = d;
    }
    ancestor[outputs[pass]] = true;
    for (int i = n - 1; i >= num_inputs; --i) {
      if (!ancestor[i]) continue;
      const Node& node = graph_.node(i);
      for (size_t slot = 0; slot < node.inputs.size(); ++slot) {
        if (IsDifferentiableEdge(node.op, slot)) ancestor[node.inputs[slot]] = true;
      }
    }
    needs_[pass].assign(n, false);
    operand_needs_[pass].assign(n, {false, false, false, false});
    for (int i = 0; i < n; ++i) needs_[pass][i] = depends[i] && ancestor[i];
    for (int i = num_inputs; i < n; ++i) {
      const Node& node = graph_.node(i);
      for (size_t slot = 0; slot < node.inputs.size(); ++slot) {
        operand_needs_[pass][i][slot] =
            IsDifferentiableEdge(node.op, slot) && needs_[pass][node.inputs[slot]];
      }
    }
    reaches_[pass] = needs_[pass][outputs[pass]];
    // a source writes its network's gradient buffer: 0 policy, 1 Q1, 2 Q2, 3 v.
    grad_buffer_[pass].assign(n, -1);
    for (int i = num_inputs; i < n; ++i) {
      const Node& node = graph_.node(i);
      if (!IsSource(node, pass)) continue;
      grad_buffer_[pass][i] = pass == kPolicyPass ? 0 : CriticBuffer(node);
      if (pass == kCriticPass && node.op == Op::kStateValue && needs_[pass][i]) {
        reaches_value_ = true;
      }
    }
  }
  binding_.policy = &policy_;
  binding_.critic = &critic_;
  binding_.value = value_;
}

LossValues LossProgram::Run(const LossBatch& batch, const NetworkParams& params, NoiseSource& noise,
                            const ParamGrads& grads) {
  auto load = [&](Op input, const float* source) {
    Matrix& m = values_[static_cast<int>(input)].data;
    std::memcpy(m.data(), source, m.size() * sizeof(float));
  };
  load(Op::kState, batch.states);
  load(Op::kNextState, batch.next_states);
  load(Op::kAction, batch.actions);
  load(Op::kReward, batch.rewards);
  values_[static_cast<int>(Op::kDiscount)].data.data()[0] = batch.discount;
  if (done_index_ >= 0) {
    METAPG_CHECK(batch.dones != nullptr) << "the graph reads done_t, the batch has no dones";
    Matrix& m = values_[done_index_].data;
    std::memcpy(m.data(), batch.dones, m.size() * sizeof(float));
  }
  // the on-policy columns, each where the graph holds its input
  const std::pair<Op, const float*> columns[] = {{Op::kLogProbOld, batch.log_probs_old},
                                                 {Op::kValueOld, batch.values_old},
                                                 {Op::kAdvantage, batch.advantages},
                                                 {Op::kReturn, batch.returns}};
  for (const auto& [op, source] : columns) {
    const int index = graph_.input_index(op);
    if (index < 0) continue;
    METAPG_CHECK(source != nullptr)
        << "the graph reads " << Info(op).name << ", the batch has none";
    Matrix& m = values_[index].data;
    std::memcpy(m.data(), source, m.size() * sizeof(float));
  }
  if (const int eps = graph_.input_index(Op::kClipEpsilon); eps >= 0) {
    values_[eps].data.data()[0] = batch.clip_epsilon;
  }
  binding_.policy_params = params.policy;
  binding_.critic_params = {params.q1, params.q2, params.qtarg1, params.qtarg2};
  binding_.value_params = params.value;
  segment_ends_ = batch.segment_ends;

  const int n = graph_.size();
  for (int i = num_inputs_; i < n; ++i) {
    const Node& node = graph_.node(i);
    Value& out = values_[i];
    if (node.op == Op::kSample) {
      noise.Fill(sample_keys_[i], std::span<float>(out.noise.data(), out.noise.size()));
    }
    OpContext context{out, operands_[i], node.inputs, binding_, {}, nullptr};
    context.segment_ends = segment_ends_;
    kernels_[i]->forward(context);
  }

  // The first network application to reach a gradient buffer overwrites it; a buffer no
  // application reaches is zeroed here (saves clearing ~0.8 MB per update at paper sizes).
  bool written[4] = {false, false, false, false};
  Backward(kPolicyPass, grads, written);
  Backward(kCriticPass, grads, written);
  if (!written[0]) std::memset(grads.policy, 0, policy_params_ * sizeof(float));
  if (!written[1]) std::memset(grads.q1, 0, critic_.parameter_count() * sizeof(float));
  if (!written[2]) std::memset(grads.q2, 0, critic_.parameter_count() * sizeof(float));
  if (!written[3] && value_ != nullptr && grads.value != nullptr) {
    std::memset(grads.value, 0, value_->parameter_count() * sizeof(float));
  }
  return {values_[graph_.policy_loss_index()].data.data()[0],
          values_[graph_.critic_loss_index()].data.data()[0]};
}

void LossProgram::Backward(int pass, const ParamGrads& grads, bool written[4]) {
  if (!reaches_[pass]) return;
  const int n = graph_.size();
  for (int i = 0; i < n; ++i) {
    if (!needs_[pass][i]) continue;
    values_[i].grad.SetZero();
    if (values_[i].type.kind == ValueKind::kDistribution) values_[i].d_scale.SetZero();
  }
  const int output = pass == kPolicyPass ? graph_.policy_loss_index() : graph_.critic_loss_index();
  values_[output].grad.data()[0] = 1.0f;
  float* const buffers[4] = {grads.policy, grads.q1, grads.q2, grads.value};
  for (int i = output; i >= num_inputs_; --i) {
    if (!needs_[pass][i]) continue;
    const Node& node = graph_.node(i);
    const int buffer = grad_buffer_[pass][i];
    OpContext context{values_[i],
                      operands_[i],
                      node.inputs,
                      binding_,
                      std::span<const bool>(operand_needs_[pass][i].data(), node.inputs.size()),
                      buffer < 0 ? nullptr : buffers[buffer]};
    context.segment_ends = segment_ends_;
    if (buffer >= 0) {
      context.param_grad_write =
          written[buffer] ? ParamGradWrite::kAccumulate : ParamGradWrite::kOverwrite;
      written[buffer] = true;
    }
    kernels_[i]->backward(context);
  }
}

}  // namespace metapg
