#include "metapg/nn/mlp.h"

#include <cmath>
#include <utility>

#include "metapg/core/check.h"
#include "metapg/tensor/gemm.h"

namespace metapg {

Mlp::Mlp(MlpShape shape) : shape_(std::move(shape)) {
  METAPG_CHECK(shape_.input_dim > 0 && shape_.output_dim > 0)
      << "input_dim " << shape_.input_dim << " output_dim " << shape_.output_dim;
  dims_.push_back(shape_.input_dim);
  for (int h : shape_.hidden_dims) {
    METAPG_CHECK(h > 0) << "hidden dim " << h;
    dims_.push_back(h);
  }
  dims_.push_back(shape_.output_dim);
  for (int l = 0; l < num_layers(); ++l) {
    weight_offsets_.push_back(parameter_count_);
    parameter_count_ += static_cast<size_t>(dims_[l]) * dims_[l + 1] + dims_[l + 1];
  }
}

void Mlp::Initialize(float* params, Rng& rng) const {
  for (int l = 0; l < num_layers(); ++l) {
    const int in = layer_input_dim(l);
    const int out = layer_output_dim(l);
    const double limit = std::sqrt(3.0 / in);
    float* w = params + weight_offset(l);
    for (size_t i = 0; i < static_cast<size_t>(in) * out; ++i) {
      w[i] = static_cast<float>(rng.Uniform(-limit, limit));
    }
    float* b = params + bias_offset(l);
    for (int j = 0; j < out; ++j) b[j] = 0.0f;
  }
}

MlpWorkspace::MlpWorkspace(const Mlp& mlp, int max_batch) : max_batch_(max_batch) {
  METAPG_CHECK(max_batch >= 0) << "max_batch " << max_batch;
  for (int l = 0; l < mlp.num_layers(); ++l) {
    activations_.emplace_back(max_batch, mlp.layer_output_dim(l));
    if (l + 1 < mlp.num_layers()) d_pre_.emplace_back(max_batch, mlp.layer_output_dim(l));
  }
}

void MlpForward(const Mlp& mlp, const float* params, const float* input, int batch,
                MlpWorkspace& ws) {
  METAPG_CHECK(batch >= 0 && batch <= ws.max_batch_)
      << "batch " << batch << " max_batch " << ws.max_batch_;
  METAPG_CHECK(static_cast<int>(ws.activations_.size()) == mlp.num_layers())
      << "workspace built for another network";
  const int last = mlp.num_layers() - 1;
  const float* x = input;
  for (int l = 0; l <= last; ++l) {
    const int in = mlp.layer_input_dim(l);
    const int out = mlp.layer_output_dim(l);
    float* y = ws.activations_[l].data();
    Gemm(false, false, batch, out, in, 1.0f, x, in, params + mlp.weight_offset(l), out, 0.0f, y,
         out);
    // bias and ReLU in one pass over the product.
    const float* b = params + mlp.bias_offset(l);
    if (l < last) {
      for (int r = 0; r < batch; ++r) {
        float* row = y + static_cast<size_t>(r) * out;
        for (int j = 0; j < out; ++j) {
          const float v = row[j] + b[j];
          row[j] = v > 0.0f ? v : 0.0f;
        }
      }
    } else {
      for (int r = 0; r < batch; ++r) {
        float* row = y + static_cast<size_t>(r) * out;
        for (int j = 0; j < out; ++j) row[j] += b[j];
      }
    }
    x = y;
  }
  ws.batch_ = batch;
  ws.last_input_ = input;
}

void MlpBackward(const Mlp& mlp, const float* params, const float* input, const float* d_output,
                 MlpWorkspace& ws, float* d_params, float* d_input) {
  METAPG_CHECK(input == ws.last_input_) << "backward input differs from the last forward's";
  if (d_params == nullptr && d_input == nullptr) return;
  const int batch = ws.batch_;
  const int last = mlp.num_layers() - 1;
  // the output layer is linear: its pre-activation gradient is d_output itself.
  const float* d_pre = d_output;
  for (int l = last; l >= 0; --l) {
    const int in = mlp.layer_input_dim(l);
    const int out = mlp.layer_output_dim(l);
    const float* x = l == 0 ? input : ws.activations_[l - 1].data();
    const float* w = params + mlp.weight_offset(l);
    if (d_params != nullptr) {
      // dW += x^T d_pre; db += column sums of d_pre.
      Gemm(true, false, in, out, batch, 1.0f, x, in, d_pre, out, 1.0f,
           d_params + mlp.weight_offset(l), out);
      float* db = d_params + mlp.bias_offset(l);
      for (int r = 0; r < batch; ++r) {
        const float* row = d_pre + static_cast<size_t>(r) * out;
        for (int j = 0; j < out; ++j) db[j] += row[j];
      }
    }
    if (l > 0) {
      // d_pre of layer l-1 = (d_pre W^T) masked by where its ReLU was active.
      float* d_prev = ws.d_pre_[l - 1].data();
      Gemm(false, true, batch, in, out, 1.0f, d_pre, out, w, out, 0.0f, d_prev, in);
      const size_t n = static_cast<size_t>(batch) * in;
      for (size_t i = 0; i < n; ++i) d_prev[i] = x[i] > 0.0f ? d_prev[i] : 0.0f;
      d_pre = d_prev;
    } else if (d_input != nullptr) {
      Gemm(false, true, batch, in, out, 1.0f, d_pre, out, w, out, 1.0f, d_input, in);
    }
  }
}

}  // namespace metapg
