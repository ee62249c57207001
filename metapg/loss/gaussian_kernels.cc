#include "metapg/loss/gaussian_kernels.h"

#include <algorithm>

#include "metapg/nn/gaussian.h"

namespace metapg {
namespace {

const float* LogStd(const OpContext& c) {
  return c.networks.policy_params + c.networks.policy->parameter_count();
}

void ActionDistForward(OpContext& c) {
  const Value& state = *c.in[1];
  const int batch = state.data.rows();
  const int action_dim = c.out.data.cols();
  MlpForward(*c.networks.policy, c.networks.policy_params, state.data.data(), batch,
             *c.out.workspace);
  GaussianHeadForward(c.out.workspace->output(), LogStd(c), batch, action_dim, c.out.data.data(),
                      c.out.scale.data());
}

void ActionDistBackward(OpContext& c) {
  Value& state = *c.in[1];
  const int batch = state.data.rows();
  const int action_dim = c.out.data.cols();
  c.out.d_net_out.SetZero();
  float* d_log_std = c.param_grad + c.networks.policy->parameter_count();
  if (c.param_grad_write == ParamGradWrite::kOverwrite) std::fill_n(d_log_std, action_dim, 0.0f);
  GaussianHeadBackward(c.out.scale.data(), c.out.grad.data(), c.out.d_scale.data(), batch,
                       action_dim, c.out.d_net_out.data(), d_log_std);
  MlpBackward(*c.networks.policy, c.networks.policy_params, state.data.data(),
              c.out.d_net_out.data(), *c.out.workspace, c.param_grad,
              c.operand_needs_grad[1] ? state.grad.data() : nullptr, c.param_grad_write);
}

void SampleForward(OpContext& c) {
  const Value& dist = *c.in[0];
  GaussianSample(dist.data.data(), dist.scale.data(), c.out.noise.data(),
                 static_cast<int>(c.out.data.size()), c.out.data.data());
}

void SampleBackward(OpContext& c) {
  if (!c.operand_needs_grad[0]) return;
  Value& dist = *c.in[0];
  GaussianSampleBackward(c.out.noise.data(), c.out.grad.data(), static_cast<int>(c.out.data.size()),
                         dist.grad.data(), dist.d_scale.data());
}

void LogProbForward(OpContext& c) {
  const Value& dist = *c.in[0];
  const Value& action = *c.in[1];
  GaussianLogProb(dist.data.data(), dist.scale.data(), action.data.data(), action.data.rows(),
                  action.data.cols(), c.out.data.data());
}

void LogProbBackward(OpContext& c) {
  Value& dist = *c.in[0];
  Value& action = *c.in[1];
  const bool to_dist = c.operand_needs_grad[0];
  GaussianLogProbBackward(dist.data.data(), dist.scale.data(), action.data.data(),
                          c.out.grad.data(), action.data.rows(), action.data.cols(),
                          to_dist ? dist.grad.data() : nullptr,
                          to_dist ? dist.d_scale.data() : nullptr,
                          c.operand_needs_grad[1] ? action.grad.data() : nullptr);
}

const OpKernel kGaussian[] = {
    {Op::kActionDist, ActionDistForward, ActionDistBackward},
    {Op::kSample, SampleForward, SampleBackward},
    {Op::kLogProb, LogProbForward, LogProbBackward},
};

}  // namespace

const OpKernel* GaussianKernel(Op op) {
  for (const OpKernel& kernel : kGaussian) {
    if (kernel.op == op) return &kernel;
  }
  return nullptr;
}

}  // namespace metapg
