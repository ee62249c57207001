// The Gaussian head of ppo_continuous_action.py against LibTorch (double):
// torch.distributions.Normal's log_prob and entropy written out, and autograd gradients of
// every kernel, including the log-std's sum over the batch.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/nn/gaussian.h"
#include "metapg/nn/torch_test_util.h"

namespace metapg {
namespace {

using testing_util::ExpectClose;
using testing_util::ToTorch;

constexpr double kRel = 1e-5;

class GaussianTorchTest : public ::testing::Test {
 protected:
  void SetUp() override { torch::set_num_threads(1); }
};

std::vector<float> Random(size_t n, Rng& rng, double lo, double hi) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.Uniform(lo, hi));
  return v;
}

TEST_F(GaussianTorchTest, HeadBroadcastsExpLogStdAndSumsItsGradientOverTheBatch) {
  const int batch = 6, a_dim = 3;
  Rng rng(1);
  const std::vector<float> net_out = Random(batch * a_dim, rng, -3.0, 3.0);
  const std::vector<float> log_std = Random(a_dim, rng, -2.0, 1.0);
  std::vector<float> loc(batch * a_dim), scale(batch * a_dim);
  GaussianHeadForward(net_out.data(), log_std.data(), batch, a_dim, loc.data(), scale.data());

  const auto out = ToTorch(net_out.data(), {batch, a_dim}).requires_grad_();
  const auto ls = ToTorch(log_std.data(), {a_dim}).requires_grad_();
  const auto scale_t = ls.exp().expand({batch, a_dim});
  ExpectClose(loc.data(), out, kRel, "loc");
  ExpectClose(scale.data(), scale_t, kRel, "scale");

  const std::vector<float> d_loc = Random(batch * a_dim, rng, -1.0, 1.0);
  const std::vector<float> d_scale = Random(batch * a_dim, rng, -1.0, 1.0);
  ((out * ToTorch(d_loc.data(), {batch, a_dim})).sum() +
   (scale_t * ToTorch(d_scale.data(), {batch, a_dim})).sum())
      .backward();
  std::vector<float> d_out = Random(batch * a_dim, rng, -1.0, 1.0),
                     d_ls = Random(a_dim, rng, -1, 1);
  const std::vector<float> d_out0 = d_out, d_ls0 = d_ls;
  GaussianHeadBackward(scale.data(), d_loc.data(), d_scale.data(), batch, a_dim, d_out.data(),
                       d_ls.data());
  ExpectClose(d_out.data(), ToTorch(d_out0.data(), {batch, a_dim}) + out.grad(), kRel,
              "d_net_out (accumulated)");
  ExpectClose(d_ls.data(), ToTorch(d_ls0.data(), {a_dim}) + ls.grad(), kRel,
              "d_log_std (accumulated)");
}

TEST_F(GaussianTorchTest, SampleIsLocPlusScaleTimesNoiseWithItsGradients) {
  const int n = 50;
  Rng rng(2);
  const std::vector<float> loc = Random(n, rng, -2, 2), scale = Random(n, rng, 0.1, 2),
                           noise = Random(n, rng, -3, 3), d_a = Random(n, rng, -1, 1);
  std::vector<float> a(n);
  GaussianSample(loc.data(), scale.data(), noise.data(), n, a.data());
  const auto tl = ToTorch(loc.data(), {n}).requires_grad_();
  const auto ts = ToTorch(scale.data(), {n}).requires_grad_();
  const auto ta = tl + ts * ToTorch(noise.data(), {n});
  ExpectClose(a.data(), ta, kRel, "action");
  (ta * ToTorch(d_a.data(), {n})).sum().backward();
  std::vector<float> d_loc(n), d_scale(n);
  GaussianSampleBackward(noise.data(), d_a.data(), n, d_loc.data(), d_scale.data());
  ExpectClose(d_loc.data(), tl.grad(), kRel, "d_loc");
  ExpectClose(d_scale.data(), ts.grad(), kRel, "d_scale");
}

TEST_F(GaussianTorchTest, LogProbIsNormalsSummedOverActionDimsWithItsGradients) {
  const int batch = 9, a_dim = 2;
  Rng rng(3);
  const std::vector<float> loc = Random(batch * a_dim, rng, -1.5, 1.5);
  const std::vector<float> scale = Random(batch * a_dim, rng, 0.05, 2.5);
  // actions in and well beyond the bounds [-1, 1]: the Gaussian is not squashed
  const std::vector<float> action = Random(batch * a_dim, rng, -3.0, 3.0);
  std::vector<float> log_prob(batch);
  GaussianLogProb(loc.data(), scale.data(), action.data(), batch, a_dim, log_prob.data());

  const auto tl = ToTorch(loc.data(), {batch, a_dim}).requires_grad_();
  const auto ts = ToTorch(scale.data(), {batch, a_dim}).requires_grad_();
  const auto ta = ToTorch(action.data(), {batch, a_dim}).requires_grad_();
  const auto z = (ta - tl) / ts;
  const auto ref = (-0.5 * z * z - ts.log() - 0.5 * std::log(2.0 * M_PI)).sum(1);
  ExpectClose(log_prob.data(), ref, kRel, "log_prob");

  const std::vector<float> g = Random(batch, rng, -1, 1);
  (ref * ToTorch(g.data(), {batch})).sum().backward();
  std::vector<float> d_loc(batch * a_dim), d_scale(batch * a_dim), d_action(batch * a_dim);
  GaussianLogProbBackward(loc.data(), scale.data(), action.data(), g.data(), batch, a_dim,
                          d_loc.data(), d_scale.data(), d_action.data());
  ExpectClose(d_loc.data(), tl.grad(), kRel, "d_loc");
  ExpectClose(d_scale.data(), ts.grad(), kRel, "d_scale");
  ExpectClose(d_action.data(), ta.grad(), kRel, "d_action");
}

TEST_F(GaussianTorchTest, EntropyIsNormalsSummedOverActionDims) {
  Rng rng(4);
  const std::vector<float> log_std = Random(4, rng, -3, 2);
  const auto ls = ToTorch(log_std.data(), {4});
  const double ref = (0.5 + 0.5 * std::log(2.0 * M_PI) + ls).sum().item<double>();
  EXPECT_NEAR(GaussianEntropy(log_std.data(), 4), ref, 1e-12);
  // the sampled estimate −E[log π] agrees with the closed form
  const int n = 20000;
  std::vector<float> loc(n * 4, 0.3f), scale(n * 4), noise(n * 4), a(n * 4), lp(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < 4; ++j) scale[i * 4 + j] = std::exp(log_std[j]);
  }
  for (float& x : noise) x = static_cast<float>(rng.Normal());
  GaussianSample(loc.data(), scale.data(), noise.data(), n * 4, a.data());
  GaussianLogProb(loc.data(), scale.data(), a.data(), n, 4, lp.data());
  double mean = 0.0;
  for (float x : lp) mean -= x / n;
  EXPECT_NEAR(mean, ref, 0.05);
}

}  // namespace
}  // namespace metapg
