// The categorical head against LibTorch (double): log_softmax, its autograd gradient, the
// entropy and inverse-CDF sampling from the same uniforms.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <vector>

#include "metapg/core/rng.h"
#include "metapg/nn/categorical.h"
#include "metapg/nn/torch_test_util.h"

namespace metapg {
namespace {

using testing_util::ExpectClose;
using testing_util::ToTorch;

constexpr double kRel = 1e-6;

class CategoricalTorchTest : public ::testing::Test {
 protected:
  void SetUp() override { torch::set_num_threads(1); }
};

std::vector<float> Random(size_t n, Rng& rng, double lo, double hi) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.Uniform(lo, hi));
  return v;
}

TEST_F(CategoricalTorchTest, LogSoftmaxAndGradientMatchAutograd) {
  const int batch = 9, n = 4;
  Rng rng(1);
  std::vector<float> logits = Random(batch * n, rng, -5.0, 5.0);
  // rows a naive softmax overflows (exp(100)) or underflows to log 0
  for (int j = 0; j < n; ++j) logits[n + j] = 100.0f + j;
  for (int j = 0; j < n; ++j) logits[2 * n + j] = j == 0 ? 0.0f : -100.0f;
  std::vector<float> log_probs(batch * n);
  CategoricalLogSoftmax(logits.data(), batch, n, log_probs.data());
  const torch::Tensor z = ToTorch(logits.data(), {batch, n}).requires_grad_();
  const torch::Tensor ref = torch::log_softmax(z, 1);
  ExpectClose(log_probs.data(), ref, kRel, "log_probs");

  const std::vector<float> g = Random(batch * n, rng, -1.0, 1.0);
  (ref * ToTorch(g.data(), {batch, n})).sum().backward();
  const std::vector<float> prefill = Random(batch * n, rng, -1.0, 1.0);
  std::vector<float> d_logits = prefill;
  CategoricalLogSoftmaxBackward(log_probs.data(), g.data(), batch, n, d_logits.data());
  ExpectClose(d_logits.data(), ToTorch(prefill.data(), {batch, n}) + z.grad(), kRel, "d_logits");

  std::vector<float> probs(batch * n);
  CategoricalProbs(log_probs.data(), batch * n, probs.data());
  ExpectClose(probs.data(), torch::softmax(z, 1), kRel, "probs");
}

TEST_F(CategoricalTorchTest, EntropyMatchesTorch) {
  const int batch = 6, n = 3;
  Rng rng(2);
  const std::vector<float> logits = Random(batch * n, rng, -4.0, 4.0);
  std::vector<float> log_probs(batch * n), entropy(batch);
  CategoricalLogSoftmax(logits.data(), batch, n, log_probs.data());
  CategoricalEntropy(log_probs.data(), batch, n, entropy.data());
  const torch::Tensor lp = torch::log_softmax(ToTorch(logits.data(), {batch, n}), 1);
  ExpectClose(entropy.data(), -(lp.exp() * lp).sum(1), kRel, "entropy");
}

TEST_F(CategoricalTorchTest, SampleIsTheInverseCdfOfTheUniform) {
  const int batch = 400, n = 5;
  Rng rng(3);
  const std::vector<float> logits = Random(batch * n, rng, -3.0, 3.0);
  const std::vector<float> u = Random(batch, rng, 0.0, 1.0);
  std::vector<float> log_probs(batch * n), index(batch);
  CategoricalLogSoftmax(logits.data(), batch, n, log_probs.data());
  CategoricalSample(log_probs.data(), u.data(), batch, n, index.data());
  const torch::Tensor p = torch::softmax(ToTorch(logits.data(), {batch, n}), 1);
  const torch::Tensor below = p.cumsum(1) <= ToTorch(u.data(), {batch, 1});
  const torch::Tensor ref = below.sum(1).clamp_max(n - 1).to(torch::kFloat64);
  int distinct = 0;
  for (int i = 0; i < batch; ++i) {
    EXPECT_EQ(index[i], ref[i].item<double>()) << "row " << i << " u " << u[i];
    distinct += index[i] != index[0];
  }
  EXPECT_GT(distinct, 0);
}

}  // namespace
}  // namespace metapg
