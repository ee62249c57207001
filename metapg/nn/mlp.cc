#include "metapg/nn/mlp.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "metapg/core/check.h"
#include "metapg/tensor/gemm.h"
#include "metapg/tensor/product_engine.h"

namespace metapg {
namespace {

// The element-wise passes around the products, built for AVX-512, AVX2 and baseline x86-64
// (the build is portable): adds and compares only, so every clone gives the same bits.
// Measured (perf, update_bench at Cartpole sizes): these passes took ~90 µs of a 1.5 ms
// update as baseline SSE2 code.
#define METAPG_ELEMENTWISE __attribute__((target_clones("avx512f", "avx2", "default")))

METAPG_ELEMENTWISE void AddBiasRelu(float* y, const float* b, int rows, int cols) {
  for (int r = 0; r < rows; ++r) {
    float* __restrict row = y + static_cast<size_t>(r) * cols;
    for (int j = 0; j < cols; ++j) {
      const float v = row[j] + b[j];
      row[j] = v > 0.0f ? v : 0.0f;
    }
  }
}

METAPG_ELEMENTWISE void AddBias(float* y, const float* b, int rows, int cols) {
  for (int r = 0; r < rows; ++r) {
    float* __restrict row = y + static_cast<size_t>(r) * cols;
    for (int j = 0; j < cols; ++j) row[j] += b[j];
  }
}

// y = tanh(y + b), row by row (std::tanh: the same bits in every clone).
METAPG_ELEMENTWISE void AddBiasTanh(float* y, const float* b, int rows, int cols) {
  for (int r = 0; r < rows; ++r) {
    float* __restrict row = y + static_cast<size_t>(r) * cols;
    for (int j = 0; j < cols; ++j) row[j] = std::tanh(row[j] + b[j]);
  }
}

// d[i] *= 1 − x[i]², x the tanh output.
METAPG_ELEMENTWISE void MaskByTanh(float* __restrict d, const float* __restrict x, size_t n) {
  for (size_t i = 0; i < n; ++i) d[i] *= 1.0f - x[i] * x[i];
}

// d[i] = 0 where the ReLU output x[i] was not positive.
METAPG_ELEMENTWISE void MaskByRelu(float* __restrict d, const float* __restrict x, size_t n) {
  for (size_t i = 0; i < n; ++i) d[i] = x[i] > 0.0f ? d[i] : 0.0f;
}

// db (+)= column sums of d [rows, cols], summed row by row in order.
METAPG_ELEMENTWISE void ColumnSums(const float* d, int rows, int cols, float* __restrict db,
                                   bool overwrite) {
  if (overwrite) {
    for (int j = 0; j < cols; ++j) db[j] = 0.0f;
  }
  for (int r = 0; r < rows; ++r) {
    const float* __restrict row = d + static_cast<size_t>(r) * cols;
    for (int j = 0; j < cols; ++j) db[j] += row[j];
  }
}

#undef METAPG_ELEMENTWISE

bool RowIsZero(const float* row, int cols) {
  for (int j = 0; j < cols; ++j) {
    if (row[j] != 0.0f) return false;  // NaN is not zero: it propagates
  }
  return true;
}

void GatherRows(const float* source, int cols, const std::vector<int>& rows, float* target) {
  for (size_t i = 0; i < rows.size(); ++i) {
    std::memcpy(target + i * cols, source + static_cast<size_t>(rows[i]) * cols,
                cols * sizeof(float));
  }
}

}  // namespace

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

void Mlp::InitializeOrthogonal(float* params, Rng& rng, double hidden_gain,
                               double output_gain) const {
  for (int l = 0; l < num_layers(); ++l) {
    const int in = layer_input_dim(l);
    const int out = layer_output_dim(l);
    const double gain = l + 1 == num_layers() ? output_gain : hidden_gain;
    // q: [rows, cols] with orthonormal columns, rows >= cols, by modified Gram-Schmidt in
    // double on a Gaussian matrix, each column's sign that of R's diagonal (positive here).
    const int rows = std::max(in, out), cols = std::min(in, out);
    std::vector<double> q(static_cast<size_t>(rows) * cols);
    for (double& x : q) x = rng.Normal();
    for (int j = 0; j < cols; ++j) {
      for (int k = 0; k < j; ++k) {
        double dot = 0.0;
        for (int i = 0; i < rows; ++i) dot += q[i * cols + k] * q[i * cols + j];
        for (int i = 0; i < rows; ++i) q[i * cols + j] -= dot * q[i * cols + k];
      }
      double norm = 0.0;
      for (int i = 0; i < rows; ++i) norm += q[i * cols + j] * q[i * cols + j];
      norm = std::sqrt(norm);
      for (int i = 0; i < rows; ++i) q[i * cols + j] /= norm;
    }
    // the weight is [in, out]: q itself when in >= out, else its transpose.
    float* w = params + weight_offset(l);
    for (int i = 0; i < in; ++i) {
      for (int j = 0; j < out; ++j) {
        const double v = in >= out ? q[i * cols + j] : q[j * cols + i];
        w[static_cast<size_t>(i) * out + j] = static_cast<float>(gain * v);
      }
    }
    float* b = params + bias_offset(l);
    for (int j = 0; j < out; ++j) b[j] = 0.0f;
  }
}

MlpWorkspace::MlpWorkspace(const Mlp& mlp, int max_batch) : max_batch_(max_batch) {
  METAPG_CHECK(max_batch >= 0) << "max_batch " << max_batch;
  const int layers = mlp.num_layers();
  for (int l = 0; l < layers; ++l) {
    activations_.emplace_back(max_batch, mlp.layer_output_dim(l));
    if (l + 1 < layers) {
      d_pre_.emplace_back(max_batch, mlp.layer_output_dim(l));
      packed_activations_.emplace_back(max_batch, mlp.layer_output_dim(l));
    }
  }
  live_rows_.reserve(max_batch);
  packed_input_ = Matrix(max_batch, mlp.layer_input_dim(0));
  packed_d_output_ = Matrix(max_batch, mlp.layer_output_dim(layers - 1));
  packed_d_input_ = Matrix(max_batch, mlp.layer_input_dim(0));
  layer_inputs_.resize(layers);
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
    const float* w = params + mlp.weight_offset(l);
    const float* b = params + mlp.bias_offset(l);
    if (l < last && mlp.shape().activation == Activation::kTanh) {
      Gemm(false, false, batch, out, in, 1.0f, x, in, w, out, 0.0f, y, out);
      AddBiasTanh(y, b, batch, out);
    } else if (!GemmWithBias(batch, out, in, x, in, w, out, b, /*relu=*/l < last, y, out)) {
      // off the matrix engine (f32, thin layers) the bias and the ReLU are a pass of their own.
      if (l < last) {
        AddBiasRelu(y, b, batch, out);
      } else {
        AddBias(y, b, batch, out);
      }
    }
    x = y;
  }
  ws.batch_ = batch;
  ws.last_input_ = input;
}

namespace {

// The backward products over `batch` rows; layer_inputs[l] is what layer l multiplied in the
// forward, for those rows. The input gradient goes to d_input with the given beta
// (1: accumulate, 0: overwrite).
void BackwardOverRows(const Mlp& mlp, const float* params, const float* d_output, int batch,
                      const std::vector<const float*>& layer_inputs, std::vector<Matrix>& d_pre_ws,
                      float* d_params, bool overwrite_params, float* d_input, float d_input_beta) {
  const int last = mlp.num_layers() - 1;
  // the output layer is linear: its pre-activation gradient is d_output itself.
  const float* d_pre = d_output;
  for (int l = last; l >= 0; --l) {
    const int in = mlp.layer_input_dim(l);
    const int out = mlp.layer_output_dim(l);
    const float* x = layer_inputs[l];
    const float* w = params + mlp.weight_offset(l);
    if (d_params != nullptr) {
      // dW (+)= x^T d_pre; db (+)= column sums of d_pre.
      Gemm(true, false, in, out, batch, 1.0f, x, in, d_pre, out, overwrite_params ? 0.0f : 1.0f,
           d_params + mlp.weight_offset(l), out);
      ColumnSums(d_pre, batch, out, d_params + mlp.bias_offset(l), overwrite_params);
    }
    if (l > 0) {
      // d_pre of layer l-1 = (d_pre W^T) times the activation's derivative (for ReLU, masked
      // by where it was active).
      float* d_prev = d_pre_ws[l - 1].data();
      Gemm(false, true, batch, in, out, 1.0f, d_pre, out, w, out, 0.0f, d_prev, in);
      if (mlp.shape().activation == Activation::kTanh) {
        MaskByTanh(d_prev, x, static_cast<size_t>(batch) * in);
      } else {
        MaskByRelu(d_prev, x, static_cast<size_t>(batch) * in);
      }
      d_pre = d_prev;
    } else if (d_input != nullptr) {
      Gemm(false, true, batch, in, out, 1.0f, d_pre, out, w, out, d_input_beta, d_input, in);
    }
  }
}

}  // namespace

void MlpBackward(const Mlp& mlp, const float* params, const float* input, const float* d_output,
                 MlpWorkspace& ws, float* d_params, float* d_input, ParamGradWrite param_write) {
  METAPG_CHECK(input == ws.last_input_) << "backward input differs from the last forward's";
  if (d_params == nullptr && d_input == nullptr) return;
  const int batch = ws.batch_;
  const int layers = mlp.num_layers();
  const int input_dim = mlp.layer_input_dim(0);
  const int output_dim = mlp.layer_output_dim(layers - 1);
  const bool overwrite = param_write == ParamGradWrite::kOverwrite;

  ws.live_rows_.clear();
  for (int r = 0; r < batch; ++r) {
    if (!RowIsZero(d_output + static_cast<size_t>(r) * output_dim, output_dim)) {
      ws.live_rows_.push_back(r);
    }
  }
  const int live = static_cast<int>(ws.live_rows_.size());
  // packing costs a copy of each row's activations; below an eighth of zero rows it does not
  // pay for itself. A matrix engine with a primitive per shape wants M fixed: no packing.
  if (ProductShapesFixed() || 8 * (batch - live) < batch) {
    ws.layer_inputs_[0] = input;
    for (int l = 1; l < layers; ++l) ws.layer_inputs_[l] = ws.activations_[l - 1].data();
    BackwardOverRows(mlp, params, d_output, batch, ws.layer_inputs_, ws.d_pre_, d_params, overwrite,
                     d_input, 1.0f);
    return;
  }
  GatherRows(input, input_dim, ws.live_rows_, ws.packed_input_.data());
  ws.layer_inputs_[0] = ws.packed_input_.data();
  for (int l = 1; l < layers; ++l) {
    GatherRows(ws.activations_[l - 1].data(), mlp.layer_input_dim(l), ws.live_rows_,
               ws.packed_activations_[l - 1].data());
    ws.layer_inputs_[l] = ws.packed_activations_[l - 1].data();
  }
  GatherRows(d_output, output_dim, ws.live_rows_, ws.packed_d_output_.data());
  BackwardOverRows(mlp, params, ws.packed_d_output_.data(), live, ws.layer_inputs_, ws.d_pre_,
                   d_params, overwrite, d_input == nullptr ? nullptr : ws.packed_d_input_.data(),
                   0.0f);
  if (d_input == nullptr) return;
  for (int i = 0; i < live; ++i) {
    const float* packed = ws.packed_d_input_.data() + static_cast<size_t>(i) * input_dim;
    float* row = d_input + static_cast<size_t>(ws.live_rows_[i]) * input_dim;
    for (int j = 0; j < input_dim; ++j) row[j] += packed[j];
  }
}

}  // namespace metapg
