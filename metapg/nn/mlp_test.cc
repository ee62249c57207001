#include "metapg/nn/mlp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "metapg/core/rng.h"

namespace metapg {
namespace {

MlpShape PaperCriticShape() {
  return MlpShape{.input_dim = 6, .hidden_dims = {256, 256}, .output_dim = 1};
}

TEST(MlpTest, LayoutIsWeightThenBiasPerLayer) {
  const Mlp mlp(MlpShape{.input_dim = 3, .hidden_dims = {4, 5}, .output_dim = 2});
  ASSERT_EQ(mlp.num_layers(), 3);
  EXPECT_EQ(mlp.layer_input_dim(0), 3);
  EXPECT_EQ(mlp.layer_output_dim(0), 4);
  EXPECT_EQ(mlp.layer_input_dim(2), 5);
  EXPECT_EQ(mlp.layer_output_dim(2), 2);
  EXPECT_EQ(mlp.weight_offset(0), 0u);
  EXPECT_EQ(mlp.bias_offset(0), 12u);
  EXPECT_EQ(mlp.weight_offset(1), 16u);
  EXPECT_EQ(mlp.bias_offset(1), 36u);
  EXPECT_EQ(mlp.weight_offset(2), 41u);
  EXPECT_EQ(mlp.bias_offset(2), 51u);
  EXPECT_EQ(mlp.parameter_count(), 53u);
}

TEST(MlpTest, NoHiddenLayersIsOneLinearLayer) {
  const Mlp mlp(MlpShape{.input_dim = 2, .hidden_dims = {}, .output_dim = 1});
  ASSERT_EQ(mlp.num_layers(), 1);
  const std::vector<float> params = {2.0f, -3.0f, 0.5f};  // w = [2, -3]^T, b = 0.5
  const std::vector<float> input = {1.0f, 1.0f, -1.0f, 2.0f};
  MlpWorkspace ws(mlp, 2);
  MlpForward(mlp, params.data(), input.data(), 2, ws);
  EXPECT_FLOAT_EQ(ws.output()[0], -0.5f);  // linear: no ReLU on the output
  EXPECT_FLOAT_EQ(ws.output()[1], -7.5f);
}

// CleanRL's layer_init: W·gain with orthonormal columns (in >= out) or rows (in < out), zero
// biases, the last layer with its own gain; deterministic for a seed.
TEST(MlpTest, InitializeOrthogonalGivesOrthonormalWeightsTimesTheGain) {
  const Mlp mlp(MlpShape{.input_dim = 4, .hidden_dims = {64, 64}, .output_dim = 2});
  std::vector<float> params(mlp.parameter_count(), 1.0f);
  Rng rng(5);
  mlp.InitializeOrthogonal(params.data(), rng, std::sqrt(2.0), 0.01);
  for (int l = 0; l < mlp.num_layers(); ++l) {
    SCOPED_TRACE(l);
    const int in = mlp.layer_input_dim(l), out = mlp.layer_output_dim(l);
    const double gain = l + 1 == mlp.num_layers() ? 0.01 : std::sqrt(2.0);
    const float* w = params.data() + mlp.weight_offset(l);
    // the Gram matrix of the shorter side is gain²·I
    const int k = std::min(in, out);
    for (int a = 0; a < k; ++a) {
      for (int b = 0; b < k; ++b) {
        double dot = 0.0;
        for (int i = 0; i < std::max(in, out); ++i) {
          dot += in >= out ? double{w[i * out + a]} * w[i * out + b]
                           : double{w[a * out + i]} * w[b * out + i];
        }
        EXPECT_NEAR(dot, a == b ? gain * gain : 0.0, 1e-5 * gain * gain);
      }
    }
    for (int j = 0; j < out; ++j) EXPECT_EQ(params[mlp.bias_offset(l) + j], 0.0f);
  }
  std::vector<float> again(mlp.parameter_count());
  Rng same(5);
  mlp.InitializeOrthogonal(again.data(), same, std::sqrt(2.0), 0.01);
  EXPECT_EQ(params, again);
}

TEST(MlpTest, TanhHiddenLayersSquashAndTheOutputStaysLinear) {
  const Mlp mlp(MlpShape{
      .input_dim = 1, .hidden_dims = {1}, .output_dim = 1, .activation = Activation::kTanh});
  const std::vector<float> params = {2.0f, 0.5f, 3.0f, -1.0f};  // h = tanh(2x + 0.5), y = 3h − 1
  const std::vector<float> input = {0.25f};
  MlpWorkspace ws(mlp, 1);
  MlpForward(mlp, params.data(), input.data(), 1, ws);
  const double h = std::tanh(1.0);
  EXPECT_FLOAT_EQ(ws.output()[0], static_cast<float>(3 * h - 1));
  std::vector<float> d_params(4, 0.0f), d_input(1, 0.0f);
  const float d_out = 1.0f;
  MlpBackward(mlp, params.data(), input.data(), &d_out, ws, d_params.data(), d_input.data());
  const double d_pre = 3 * (1 - h * h);
  EXPECT_NEAR(d_params[0], d_pre * 0.25, 1e-6);
  EXPECT_NEAR(d_params[1], d_pre, 1e-6);
  EXPECT_NEAR(d_params[2], h, 1e-6);
  EXPECT_NEAR(d_input[0], d_pre * 2, 1e-6);
}

TEST(MlpTest, InitializeIsVarianceScalingFanInUniform) {
  const Mlp mlp(PaperCriticShape());
  std::vector<float> params(mlp.parameter_count(), 123.0f);
  Rng rng(42);
  mlp.Initialize(params.data(), rng);
  for (int l = 0; l < mlp.num_layers(); ++l) {
    const int in = mlp.layer_input_dim(l);
    const int out = mlp.layer_output_dim(l);
    const double limit = std::sqrt(3.0 / in);
    double sum = 0.0, sum_sq = 0.0;
    const size_t n = static_cast<size_t>(in) * out;
    for (size_t i = 0; i < n; ++i) {
      const double w = params[mlp.weight_offset(l) + i];
      ASSERT_LE(std::abs(w), limit) << "layer " << l;
      sum += w;
      sum_sq += w * w;
    }
    const double mean = sum / n;
    const double var = sum_sq / n - mean * mean;
    // var of U(+-sqrt(3/in)) is 1/in; the tolerance is ~5 standard errors of the estimate
    // (the estimate's relative sd is sqrt(0.8 / n)).
    EXPECT_NEAR(var * in, 1.0, 5.0 * std::sqrt(0.8 / n) + 1e-3) << "layer " << l;
    EXPECT_NEAR(mean, 0.0, 5.0 * limit / std::sqrt(3.0 * n)) << "layer " << l;
    for (int j = 0; j < out; ++j) EXPECT_EQ(params[mlp.bias_offset(l) + j], 0.0f);
  }
}

TEST(MlpTest, InitializeIsDeterministicForASeed) {
  const Mlp mlp(PaperCriticShape());
  std::vector<float> a(mlp.parameter_count()), b(mlp.parameter_count()), c(mlp.parameter_count());
  Rng rng_a(7), rng_b(7), rng_c(8);
  mlp.Initialize(a.data(), rng_a);
  mlp.Initialize(b.data(), rng_b);
  mlp.Initialize(c.data(), rng_c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// Central finite differences in float are coarse, so this uses a tiny network with smooth
// inputs away from ReLU kinks; the LibTorch test is the exact check.
TEST(MlpTest, BackwardMatchesFiniteDifferences) {
  const Mlp mlp(MlpShape{.input_dim = 3, .hidden_dims = {5}, .output_dim = 2});
  std::vector<float> params(mlp.parameter_count());
  Rng rng(11);
  mlp.Initialize(params.data(), rng);
  for (int j = 0; j < 5; ++j) params[mlp.bias_offset(0) + j] = 0.3f;
  std::vector<float> input = {0.5f, -0.2f, 0.8f, -0.4f, 0.9f, 0.1f};
  const std::vector<float> d_out = {1.0f, -0.5f, 0.25f, 2.0f};
  MlpWorkspace ws(mlp, 2);
  auto loss = [&](const std::vector<float>& p, std::vector<float>& x) {
    MlpForward(mlp, p.data(), x.data(), 2, ws);
    double s = 0.0;
    for (int i = 0; i < 4; ++i) s += ws.output()[i] * d_out[i];
    return s;
  };
  std::vector<float> d_params(mlp.parameter_count(), 0.0f), d_input(6, 0.0f);
  loss(params, input);
  MlpBackward(mlp, params.data(), input.data(), d_out.data(), ws, d_params.data(), d_input.data());
  const float h = 1e-2f;
  for (size_t i = 0; i < params.size(); ++i) {
    std::vector<float> p = params;
    p[i] += h;
    const double up = loss(p, input);
    p[i] -= 2 * h;
    const double down = loss(p, input);
    EXPECT_NEAR(d_params[i], (up - down) / (2 * h), 2e-3) << "param " << i;
  }
  for (size_t i = 0; i < input.size(); ++i) {
    std::vector<float> x = input;
    x[i] += h;
    const double up = loss(params, x);
    x[i] -= 2 * h;
    const double down = loss(params, x);
    EXPECT_NEAR(d_input[i], (up - down) / (2 * h), 2e-3) << "input " << i;
  }
}

// The backward over a batch where most output-gradient rows are zero (the packed path) must
// give what the same network gives over the live rows alone (the plain path), leave the other
// rows' input gradient as it was, and overwrite or accumulate d_params as asked.
TEST(MlpTest, BackwardSkipsZeroRowsWithTheSameGradients) {
  const Mlp mlp(MlpShape{.input_dim = 4, .hidden_dims = {16, 8}, .output_dim = 2});
  std::vector<float> params(mlp.parameter_count());
  Rng rng(21);
  mlp.Initialize(params.data(), rng);
  const int batch = 12, in = 4, out = 2;
  const std::vector<int> live = {1, 4, 5, 10};  // two thirds of the rows are zero
  std::vector<float> input(batch * in), d_out(batch * out, 0.0f);
  for (float& x : input) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
  for (int r : live) {
    for (int j = 0; j < out; ++j) d_out[r * out + j] = static_cast<float>(rng.Uniform(-1.0, 1.0));
  }
  std::vector<float> live_input, live_d_out;
  for (int r : live) {
    live_input.insert(live_input.end(), input.begin() + r * in, input.begin() + (r + 1) * in);
    live_d_out.insert(live_d_out.end(), d_out.begin() + r * out, d_out.begin() + (r + 1) * out);
  }
  const int n_live = static_cast<int>(live.size());
  MlpWorkspace ref_ws(mlp, batch);
  MlpForward(mlp, params.data(), live_input.data(), n_live, ref_ws);
  std::vector<float> ref_params(mlp.parameter_count(), 0.0f), ref_input(n_live * in, 0.0f);
  MlpBackward(mlp, params.data(), live_input.data(), live_d_out.data(), ref_ws, ref_params.data(),
              ref_input.data());

  MlpWorkspace ws(mlp, batch);
  MlpForward(mlp, params.data(), input.data(), batch, ws);
  std::vector<float> d_params(mlp.parameter_count(), 123.0f), d_input(batch * in, 0.5f);
  MlpBackward(mlp, params.data(), input.data(), d_out.data(), ws, d_params.data(), d_input.data(),
              ParamGradWrite::kOverwrite);
  for (size_t i = 0; i < d_params.size(); ++i) {
    EXPECT_NEAR(d_params[i], ref_params[i], 1e-6f) << "param " << i;
  }
  for (int r = 0, k = 0; r < batch; ++r) {
    const bool is_live = k < n_live && live[k] == r;
    for (int j = 0; j < in; ++j) {
      const float expected = is_live ? 0.5f + ref_input[k * in + j] : 0.5f;
      EXPECT_NEAR(d_input[r * in + j], expected, 1e-6f) << "row " << r << " col " << j;
    }
    k += is_live;
  }
  // a second backward accumulates.
  MlpBackward(mlp, params.data(), input.data(), d_out.data(), ws, d_params.data(), nullptr);
  for (size_t i = 0; i < d_params.size(); ++i) {
    EXPECT_NEAR(d_params[i], 2.0f * ref_params[i], 2e-6f) << "param " << i;
  }
}

TEST(MlpTest, BackwardOfAllZeroRowsOverwritesWithZeroEvenOverInfiniteActivations) {
  const Mlp mlp(MlpShape{.input_dim = 2, .hidden_dims = {3}, .output_dim = 1});
  std::vector<float> params(mlp.parameter_count(), 1.0f);
  const std::vector<float> input = {INFINITY, 1.0f, 2.0f, 3.0f};
  const std::vector<float> d_out = {0.0f, 0.0f};
  MlpWorkspace ws(mlp, 2);
  MlpForward(mlp, params.data(), input.data(), 2, ws);
  std::vector<float> d_params(mlp.parameter_count(), NAN);
  MlpBackward(mlp, params.data(), input.data(), d_out.data(), ws, d_params.data(), nullptr,
              ParamGradWrite::kOverwrite);
  for (float g : d_params) EXPECT_EQ(g, 0.0f);
}

TEST(MlpTest, RejectsBatchAboveMax) {
  const Mlp mlp(MlpShape{.input_dim = 2, .hidden_dims = {3}, .output_dim = 1});
  std::vector<float> params(mlp.parameter_count(), 0.0f), input(10, 0.0f);
  MlpWorkspace ws(mlp, 4);
  EXPECT_ANY_THROW(MlpForward(mlp, params.data(), input.data(), 5, ws));
}

}  // namespace
}  // namespace metapg
