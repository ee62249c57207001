#pragma once

// The kernels of the ops whose numbers depend on the action space, for discrete actions
// (nn/categorical.h), and of the discrete-only ops. Kernel(op, ActionSpace::kDiscrete) in
// op_kernels.h takes these where they exist and the shared rows elsewhere: the one place the
// interpreter follows the space.
//
// A categorical distribution's Value holds log π(·|s) [batch, n] in data (its adjoint in
// grad); a discrete action holds one index per row as a float [batch, 1].

#include "metapg/loss/op_kernels.h"

namespace metapg {

// The discrete kernel of `op`, or nullptr where the op's shared kernel serves both spaces.
const OpKernel* DiscreteKernel(Op op);

}  // namespace metapg
