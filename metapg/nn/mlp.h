#pragma once

// Fully connected network with ReLU (or tanh) hidden layers, forward and backward on a flat
// parameter buffer (so Adam and the Polyak update are one loop over all parameters). The workspace
// is sized once for a maximum batch; Forward and Backward allocate nothing.

#include <cstddef>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/tensor/matrix.h"

namespace metapg {

// The hidden layers' nonlinearity: ReLU (the paper's, ACME's) or tanh (CleanRL's PPO).
enum class Activation { kRelu, kTanh };

struct MlpShape {
  int input_dim = 0;
  std::vector<int> hidden_dims;
  int output_dim = 0;
  Activation activation = Activation::kRelu;
};

// Flat parameter layout: for each layer l in order: weight [in_l, out_l] row-major, then
// bias [out_l]. shape.activation after every hidden layer; the output layer is linear.
class Mlp {
 public:
  explicit Mlp(MlpShape shape);

  const MlpShape& shape() const { return shape_; }
  // Hidden layers plus the output layer.
  int num_layers() const { return static_cast<int>(dims_.size()) - 1; }
  int layer_input_dim(int l) const { return dims_[l]; }
  int layer_output_dim(int l) const { return dims_[l + 1]; }
  size_t parameter_count() const { return parameter_count_; }
  size_t weight_offset(int l) const { return weight_offsets_[l]; }
  size_t bias_offset(int l) const {
    return weight_offsets_[l] + static_cast<size_t>(dims_[l]) * dims_[l + 1];
  }

  // VarianceScaling(1.0, fan_in, uniform) weights, i.e. U(+-sqrt(3 / fan_in)), and zero
  // biases: haiku's default initializer as ACME's networks use it. Draws the weights in
  // layout order from rng.
  void Initialize(float* params, Rng& rng) const;
  // Orthogonal weights (Saxe et al. 2014, as torch.nn.init.orthogonal_ makes them: the QR
  // of a Gaussian matrix, signs fixed by R's diagonal) times hidden_gain for the hidden
  // layers and output_gain for the output layer, and zero biases: CleanRL's layer_init.
  // Draws each layer's Gaussian matrix in layout order from rng.
  void InitializeOrthogonal(float* params, Rng& rng, double hidden_gain, double output_gain) const;

 private:
  MlpShape shape_;
  std::vector<int> dims_;  // input_dim, hidden_dims..., output_dim
  std::vector<size_t> weight_offsets_;
  size_t parameter_count_ = 0;
};

// Whether MlpBackward adds its parameter gradient to d_params or overwrites it (the first
// application of a network in a pass overwrites, which saves zeroing the buffer).
enum class ParamGradWrite { kAccumulate, kOverwrite };

// Activations of one forward call, sized once for a maximum batch.
class MlpWorkspace {
 public:
  MlpWorkspace(const Mlp& mlp, int max_batch);

  int max_batch() const { return max_batch_; }
  // Batch of the last Forward (0 before any).
  int batch() const { return batch_; }
  // [batch, output_dim] of the last Forward.
  const float* output() const { return activations_.back().data(); }

 private:
  friend void MlpForward(const Mlp& mlp, const float* params, const float* input, int batch,
                         MlpWorkspace& ws);
  friend void MlpBackward(const Mlp& mlp, const float* params, const float* input,
                          const float* d_output, MlpWorkspace& ws, float* d_params, float* d_input,
                          ParamGradWrite param_write);

  int max_batch_ = 0;
  int batch_ = 0;
  const float* last_input_ = nullptr;
  // activations_[l]: post-activation output of hidden layer l, or the linear output for the
  // last.
  std::vector<Matrix> activations_;
  // d_pre_[l]: gradient w.r.t. hidden layer l's pre-activation (backward scratch).
  std::vector<Matrix> d_pre_;
  // Backward over the rows whose output gradient is not zero (see MlpBackward): their
  // indices, and those rows of the input, of each hidden activation, of d_output and of
  // d_input, packed.
  std::vector<int> live_rows_;
  Matrix packed_input_;
  std::vector<Matrix> packed_activations_;
  Matrix packed_d_output_;
  Matrix packed_d_input_;
  std::vector<const float*> layer_inputs_;  // per layer: what it multiplied in the forward
};

// Runs the network on input [batch, input_dim], 0 <= batch <= ws.max_batch().
void MlpForward(const Mlp& mlp, const float* params, const float* input, int batch,
                MlpWorkspace& ws);

// Backpropagates d_output [batch, output_dim] through the last Forward recorded in ws (same
// input pointer, still holding the same values). d_input ([batch, input_dim]) is ACCUMULATED
// (+=); d_params (parameter_count floats) is accumulated or overwritten as param_write says.
// Pass nullptr to skip either: skipping d_params skips the weight-gradient products, skipping
// d_input the first layer's input product.
//
// Rows whose output gradient is exactly zero contribute nothing to either gradient (a min of
// two critics sends each row's gradient to one of them), so when at least an eighth of the
// rows are zero the products run over the other rows only, packed. The result is the same
// up to the rounding of the shorter sums (and a zero row whose activations are infinite adds
// no NaN, which is the true gradient).
void MlpBackward(const Mlp& mlp, const float* params, const float* input, const float* d_output,
                 MlpWorkspace& ws, float* d_params, float* d_input,
                 ParamGradWrite param_write = ParamGradWrite::kAccumulate);

}  // namespace metapg
