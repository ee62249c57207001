#include "metapg/loss/discrete_kernels.h"

#include <cstring>

#include "metapg/core/check.h"
#include "metapg/nn/categorical.h"
#include "metapg/nn/mlp.h"

namespace metapg {
namespace {

// The action index of row i, checked against the number of actions.
int IndexAt(const Value& action, int i, int n) {
  const int index = static_cast<int>(action.data.data()[i]);
  METAPG_CHECK(index >= 0 && index < n && action.data.data()[i] == static_cast<float>(index))
      << "action " << action.data.data()[i] << " is not an index below " << n;
  return index;
}

const float* CriticParams(const OpContext& c) {
  const int which = c.operand_nodes[0] - static_cast<int>(Op::kQ1);
  METAPG_CHECK(which >= 0 && which < 4) << "operand 0 must be a critic input";
  return c.networks.critic_params[which];
}

// action_dist: log_softmax of the policy's logits.
void ActionDistForward(OpContext& c) {
  const Value& state = *c.in[1];
  const int batch = state.data.rows(), n = c.out.data.cols();
  MlpForward(*c.networks.policy, c.networks.policy_params, state.data.data(), batch,
             *c.out.workspace);
  CategoricalLogSoftmax(c.out.workspace->output(), batch, n, c.out.data.data());
}

void ActionDistBackward(OpContext& c) {
  Value& state = *c.in[1];
  const int batch = state.data.rows(), n = c.out.data.cols();
  c.out.d_net_out.SetZero();
  CategoricalLogSoftmaxBackward(c.out.data.data(), c.out.grad.data(), batch, n,
                                c.out.d_net_out.data());
  MlpBackward(*c.networks.policy, c.networks.policy_params, state.data.data(),
              c.out.d_net_out.data(), *c.out.workspace, c.param_grad,
              c.operand_needs_grad[1] ? state.grad.data() : nullptr, c.param_grad_write);
}

// sample: the index at the uniform Φ(ε); a discrete draw passes no gradient back.
void SampleForward(OpContext& c) {
  const Value& dist = *c.in[0];
  const int batch = dist.data.rows(), n = dist.data.cols();
  for (int i = 0; i < batch; ++i) {
    const float u = UniformFromNormal(c.out.noise.data()[i]);
    CategoricalSample(dist.data.data() + static_cast<long>(i) * n, &u, 1, n, c.out.data.data() + i);
  }
}

void NoBackward(OpContext&) {}

// log_prob: log π(a_i|s_i), picked from the row.
void LogProbForward(OpContext& c) {
  const Value& dist = *c.in[0];
  const int batch = dist.data.rows(), n = dist.data.cols();
  for (int i = 0; i < batch; ++i) {
    c.out.data.data()[i] = dist.data.data()[static_cast<long>(i) * n + IndexAt(*c.in[1], i, n)];
  }
}

void LogProbBackward(OpContext& c) {
  if (!c.operand_needs_grad[0]) return;
  Value& dist = *c.in[0];
  const int batch = dist.data.rows(), n = dist.data.cols();
  for (int i = 0; i < batch; ++i) {
    dist.grad.data()[static_cast<long>(i) * n + IndexAt(*c.in[1], i, n)] += c.out.grad.data()[i];
  }
}

// q_value: the critic on the state, its value for the action taken.
void QValueForward(OpContext& c) {
  const Value& state = *c.in[1];
  const int batch = state.data.rows(), n = c.networks.critic->shape().output_dim;
  MlpForward(*c.networks.critic, CriticParams(c), state.data.data(), batch, *c.out.workspace);
  const float* q = c.out.workspace->output();
  for (int i = 0; i < batch; ++i) {
    c.out.data.data()[i] = q[static_cast<long>(i) * n + IndexAt(*c.in[2], i, n)];
  }
}

void QValueBackward(OpContext& c) {
  Value& state = *c.in[1];
  const int batch = state.data.rows(), n = c.networks.critic->shape().output_dim;
  c.out.d_net_out.SetZero();
  for (int i = 0; i < batch; ++i) {
    c.out.d_net_out.data()[static_cast<long>(i) * n + IndexAt(*c.in[2], i, n)] =
        c.out.grad.data()[i];
  }
  MlpBackward(*c.networks.critic, CriticParams(c), state.data.data(), c.out.d_net_out.data(),
              *c.out.workspace, c.param_grad, c.operand_needs_grad[1] ? state.grad.data() : nullptr,
              c.param_grad_write);
}

// q_values: the critic on the state, every action's value.
void QValuesForward(OpContext& c) {
  const Value& state = *c.in[1];
  const int batch = state.data.rows();
  MlpForward(*c.networks.critic, CriticParams(c), state.data.data(), batch, *c.out.workspace);
  std::memcpy(c.out.data.data(), c.out.workspace->output(), c.out.data.size() * sizeof(float));
}

void QValuesBackward(OpContext& c) {
  Value& state = *c.in[1];
  MlpBackward(*c.networks.critic, CriticParams(c), state.data.data(), c.out.grad.data(),
              *c.out.workspace, c.param_grad, c.operand_needs_grad[1] ? state.grad.data() : nullptr,
              c.param_grad_write);
}

void LogProbsForward(OpContext& c) {
  std::memcpy(c.out.data.data(), c.in[0]->data.data(), c.out.data.size() * sizeof(float));
}

void LogProbsBackward(OpContext& c) {
  if (!c.operand_needs_grad[0]) return;
  float* g = c.in[0]->grad.data();
  const float* gy = c.out.grad.data();
  for (size_t k = 0; k < c.out.data.size(); ++k) g[k] += gy[k];
}

void ProbsForward(OpContext& c) {
  CategoricalProbs(c.in[0]->data.data(), static_cast<int>(c.out.data.size()), c.out.data.data());
}

// d log π = dπ / π, so the adjoint of log π is g·π.
void ProbsBackward(OpContext& c) {
  if (!c.operand_needs_grad[0]) return;
  float* g = c.in[0]->grad.data();
  const float* p = c.out.data.data();
  const float* gy = c.out.grad.data();
  for (size_t k = 0; k < c.out.data.size(); ++k) g[k] += gy[k] * p[k];
}

const OpKernel kDiscrete[] = {
    {Op::kActionDist, ActionDistForward, ActionDistBackward},
    {Op::kQValue, QValueForward, QValueBackward},
    {Op::kSample, SampleForward, NoBackward},
    {Op::kLogProb, LogProbForward, LogProbBackward},
    {Op::kQValues, QValuesForward, QValuesBackward},
    {Op::kLogProbs, LogProbsForward, LogProbsBackward},
    {Op::kProbs, ProbsForward, ProbsBackward},
};

}  // namespace

const OpKernel* DiscreteKernel(Op op) {
  for (const OpKernel& kernel : kDiscrete) {
    if (kernel.op == op) return &kernel;
  }
  return nullptr;
}

}  // namespace metapg
