#pragma once

// The numeric half of the op catalogue (metapg/graph/op.h): each op's forward and backward
// kernel, in one table. Backward kernels read the node's adjoint (out.grad, and d_scale for
// distributions) and ACCUMULATE into the adjoints of the operands that need one.

#include <array>
#include <span>

#include "metapg/graph/op.h"
#include "metapg/loss/value.h"
#include "metapg/nn/mlp.h"
#include "metapg/nn/policy_head.h"

namespace metapg {

// The networks a graph's network inputs are bound to, with their parameters.
struct NetworkBinding {
  const Mlp* policy = nullptr;
  const Mlp* critic = nullptr;  // shared shape of Q1, Q2, Qtarg1, Qtarg2
  const float* policy_params = nullptr;
  // indexed by Op::kQ1 .. Op::kQTarget2 minus Op::kQ1
  std::array<const float*, 4> critic_params = {};
  // the on-policy state-value network v (null unless the graph applies it)
  const Mlp* value = nullptr;
  const float* value_params = nullptr;
};

struct OpContext {
  Value& out;
  std::span<Value* const> in;
  std::span<const int> operand_nodes;  // node indices of the operands (networks are inputs)
  const NetworkBinding& networks;
  // backward only: which operands take an adjoint, and where a network op accumulates its
  // parameter gradient in this pass (nullptr: none).
  std::span<const bool> operand_needs_grad;
  float* param_grad = nullptr;
  ParamGradWrite param_grad_write = ParamGradWrite::kAccumulate;
  // [batch]: nonzero at the last row of each segment when the batch's rows are trajectories
  // in time order (LossBatch::segment_ends); cumsum and discounted_cumsum of [batch] values
  // restart there. nullptr: the rows are not in time order, the scans run over the batch.
  const float* segment_ends = nullptr;
};

using KernelFn = void (*)(OpContext&);

struct OpKernel {
  Op op;
  KernelFn forward;   // nullptr for inputs
  KernelFn backward;  // nullptr for inputs
};

// The kernel of `op` in a graph for continuous actions (the paper's).
const OpKernel& Kernel(Op op);
// The kernel of `op` in a graph for `space`: for discrete actions the categorical kernels of
// action_dist, q_value, sample and log_prob and the discrete-only ops (discrete_kernels.h),
// the shared row for every other op.
const OpKernel& Kernel(Op op, ActionSpace space);
// The same for a continuous graph trained on `head`: the Gaussian head's action_dist, sample
// and log_prob (gaussian_kernels.h) for PolicyHead::kGaussian.
const OpKernel& Kernel(Op op, ActionSpace space, PolicyHead head);

// Shapes a node's value takes for a batch, observation and action size.
struct Dims {
  int batch = 0;
  int obs = 0;
  int action = 0;  // action dims, or the number of actions in a graph for discrete actions
};
int RowsOf(Shape shape, const Dims& dims);
int ColsOf(Shape shape, const Dims& dims);

}  // namespace metapg
