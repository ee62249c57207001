#pragma once

// The numeric value of one graph node while the interpreter runs: a tensor, or a
// distribution's (loc, scale), with their adjoints, and the buffers a network application
// keeps between its forward and backward pass. Allocated once per compiled program.

#include <memory>

#include "metapg/graph/value_type.h"
#include "metapg/nn/mlp.h"
#include "metapg/tensor/matrix.h"

namespace metapg {

struct Value {
  ValueType type;
  Matrix data;     // a tensor's value; a distribution's loc. Scalar 1x1, [B] Bx1, [B,X] BxX
  Matrix grad;     // adjoint of data
  Matrix scale;    // distributions only
  Matrix d_scale;  // distributions only
  Matrix noise;    // samples only: the ε of tanh(loc + scale·ε)

  // network applications only
  std::unique_ptr<MlpWorkspace> workspace;
  Matrix net_input;    // critics: concat(state, action)
  Matrix d_net_input;  // critics: its adjoint
  Matrix d_net_out;    // adjoint of the network's raw output

  // Axis layout for ops "over the last axis": a [batch] tensor's last axis is the batch.
  int lanes() const { return type.shape == Shape::kBatch ? 1 : data.rows(); }
  int lane_length() const { return type.shape == Shape::kBatch ? data.rows() : data.cols(); }
};

}  // namespace metapg
