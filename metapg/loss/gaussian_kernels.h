#pragma once

// The kernels of action_dist, sample and log_prob for a continuous graph trained on the
// Gaussian head (nn/gaussian.h, CleanRL's ppo_continuous_action.py) instead of the paper's
// tanh-Gaussian. The head is a property of the trained agent, not of the graph: the same
// graph types and runs on either, and Kernel(op, space, head) in op_kernels.h picks these
// rows for PolicyHead::kGaussian.
//
// The policy's parameter buffer holds the network's parameters and then the log-std [A]
// (agent.h); action_dist reads both and its backward pass writes both gradients, honouring
// the pass's overwrite/accumulate mode for the log-std as MlpBackward does for the rest.

#include "metapg/loss/op_kernels.h"

namespace metapg {

// The Gaussian head's kernel of `op`, or nullptr where the shared kernel serves.
const OpKernel* GaussianKernel(Op op);

}  // namespace metapg
