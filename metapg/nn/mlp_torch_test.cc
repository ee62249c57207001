// MlpForward / MlpBackward against LibTorch autograd (double) on the same weights and inputs.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <string>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/nn/mlp.h"
#include "metapg/nn/torch_test_util.h"

namespace metapg {
namespace {

using testing_util::ExpectClose;
using testing_util::ToTorch;

constexpr double kRel = 1e-5;

struct MlpCase {
  std::string name;
  MlpShape shape;
  int max_batch;
  int batch;
};

// The same network in LibTorch with parameters as leaf tensors in our layout.
struct TorchMlp {
  std::vector<torch::Tensor> weights, biases;
  torch::Tensor input, output;

  TorchMlp(const Mlp& mlp, const std::vector<float>& params, const std::vector<float>& x,
           int batch) {
    input = ToTorch(x.data(), {batch, mlp.layer_input_dim(0)}).requires_grad_(true);
    torch::Tensor h = input;
    for (int l = 0; l < mlp.num_layers(); ++l) {
      const int in = mlp.layer_input_dim(l), out = mlp.layer_output_dim(l);
      weights.push_back(ToTorch(params.data() + mlp.weight_offset(l), {in, out}).requires_grad_());
      biases.push_back(ToTorch(params.data() + mlp.bias_offset(l), {out}).requires_grad_());
      h = torch::addmm(biases.back(), h, weights.back());
      if (l + 1 < mlp.num_layers()) {
        h = mlp.shape().activation == Activation::kTanh ? torch::tanh(h) : torch::relu(h);
      }
    }
    output = h;
  }
};

class MlpTorchTest : public ::testing::TestWithParam<MlpCase> {
 protected:
  void SetUp() override { torch::set_num_threads(1); }
};

std::vector<float> Random(size_t n, Rng& rng, double lo = -1.0, double hi = 1.0) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.Uniform(lo, hi));
  return v;
}

TEST_P(MlpTorchTest, ForwardAndBackwardMatchAutograd) {
  const MlpCase& c = GetParam();
  const Mlp mlp(c.shape);
  Rng rng(2024);
  std::vector<float> params(mlp.parameter_count());
  mlp.Initialize(params.data(), rng);
  // non-zero biases, so the bias path is exercised.
  for (int l = 0; l < mlp.num_layers(); ++l) {
    for (int j = 0; j < mlp.layer_output_dim(l); ++j) {
      params[mlp.bias_offset(l) + j] = static_cast<float>(rng.Uniform(-0.3, 0.3));
    }
  }
  const int in = c.shape.input_dim, out = c.shape.output_dim;
  // the workspace first sees a full batch of other data, then the batch under test.
  MlpWorkspace ws(mlp, c.max_batch);
  const std::vector<float> other = Random(static_cast<size_t>(c.max_batch) * in, rng);
  MlpForward(mlp, params.data(), other.data(), c.max_batch, ws);

  const std::vector<float> x = Random(static_cast<size_t>(c.batch) * in, rng, -2.0, 2.0);
  const std::vector<float> d_out = Random(static_cast<size_t>(c.batch) * out, rng);
  MlpForward(mlp, params.data(), x.data(), c.batch, ws);
  ASSERT_EQ(ws.batch(), c.batch);

  TorchMlp ref(mlp, params, x, c.batch);
  ExpectClose(ws.output(), ref.output, kRel, "output");
  (ref.output * ToTorch(d_out.data(), {c.batch, out})).sum().backward();
  // our layout of d_params from torch's per-tensor gradients.
  std::vector<torch::Tensor> parts;
  for (int l = 0; l < mlp.num_layers(); ++l) {
    parts.push_back(ref.weights[l].grad().reshape({-1}));
    parts.push_back(ref.biases[l].grad());
  }
  const torch::Tensor d_params_ref = torch::cat(parts);
  const torch::Tensor d_input_ref = ref.input.grad();

  // accumulation: start from non-zero buffers, expect prefill + gradient.
  const std::vector<float> params_prefill = Random(mlp.parameter_count(), rng);
  const std::vector<float> input_prefill = Random(static_cast<size_t>(c.batch) * in, rng);
  const torch::Tensor params_prefill_t =
      ToTorch(params_prefill.data(), {static_cast<int64_t>(mlp.parameter_count())});
  const torch::Tensor input_prefill_t = ToTorch(input_prefill.data(), {c.batch, in});

  {
    std::vector<float> d_params = params_prefill, d_input = input_prefill;
    MlpBackward(mlp, params.data(), x.data(), d_out.data(), ws, d_params.data(), d_input.data());
    ExpectClose(d_params.data(), params_prefill_t + d_params_ref, kRel, "d_params (both)");
    ExpectClose(d_input.data(), input_prefill_t + d_input_ref, kRel, "d_input (both)");
  }
  {
    std::vector<float> d_params = params_prefill;
    MlpBackward(mlp, params.data(), x.data(), d_out.data(), ws, d_params.data(), nullptr);
    ExpectClose(d_params.data(), params_prefill_t + d_params_ref, kRel, "d_params (only)");
  }
  {
    std::vector<float> d_input = input_prefill;
    MlpBackward(mlp, params.data(), x.data(), d_out.data(), ws, nullptr, d_input.data());
    ExpectClose(d_input.data(), input_prefill_t + d_input_ref, kRel, "d_input (only)");
  }
  {
    // two backward calls accumulate twice.
    std::vector<float> d_params(mlp.parameter_count(), 0.0f);
    MlpBackward(mlp, params.data(), x.data(), d_out.data(), ws, d_params.data(), nullptr);
    MlpBackward(mlp, params.data(), x.data(), d_out.data(), ws, d_params.data(), nullptr);
    ExpectClose(d_params.data(), 2.0 * d_params_ref, kRel, "d_params (twice)");
  }
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, MlpTorchTest,
    ::testing::Values(
        MlpCase{"Tiny", MlpShape{.input_dim = 3, .hidden_dims = {4, 5}, .output_dim = 2}, 5, 3},
        MlpCase{"TinyNoHidden", MlpShape{.input_dim = 4, .hidden_dims = {}, .output_dim = 3}, 4, 4},
        MlpCase{"PaperCritic", MlpShape{.input_dim = 6, .hidden_dims = {256, 256}, .output_dim = 1},
                64, 64},
        MlpCase{"PaperCriticSmallBatch",
                MlpShape{.input_dim = 6, .hidden_dims = {256, 256}, .output_dim = 1}, 64, 17},
        MlpCase{"PaperPolicy", MlpShape{.input_dim = 5, .hidden_dims = {256, 256}, .output_dim = 2},
                64, 32},
        // CleanRL's PPO networks: tanh hidden layers
        MlpCase{"PpoTanh",
                MlpShape{.input_dim = 4,
                         .hidden_dims = {64, 64},
                         .output_dim = 2,
                         .activation = Activation::kTanh},
                128, 128},
        MlpCase{"TinyTanh",
                MlpShape{.input_dim = 3,
                         .hidden_dims = {4, 5},
                         .output_dim = 1,
                         .activation = Activation::kTanh},
                5, 3}),
    [](const ::testing::TestParamInfo<MlpCase>& info) { return info.param.name; });

}  // namespace
}  // namespace metapg
