// The tanh-Gaussian head against LibTorch (double) expressions of ACME's
// NormalTanhDistribution and their autograd gradients.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/nn/tanh_gaussian.h"
#include "metapg/nn/torch_test_util.h"

namespace metapg {
namespace {

using testing_util::ExpectClose;
using testing_util::ToTorch;

constexpr double kRel = 1e-5;

class TanhGaussianTorchTest : public ::testing::Test {
 protected:
  void SetUp() override { torch::set_num_threads(1); }
};

std::vector<float> Random(size_t n, Rng& rng, double lo, double hi) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.Uniform(lo, hi));
  return v;
}

// ACME's TanhTransformedDistribution.log_prob summed over the last axis, in double.
torch::Tensor TorchLogProb(const torch::Tensor& loc, const torch::Tensor& scale,
                           const torch::Tensor& action) {
  const double clip = static_cast<double>(kLogProbClip);
  const double atanh_clip = std::atanh(clip);
  const double log_width = std::log(1.0 - clip);
  const torch::Tensor event = torch::clamp(action, -clip, clip);
  const torch::Tensor u = torch::atanh(event);
  const torch::Tensor z = (u - loc) / scale;
  const torch::Tensor log_det = 2.0 * (std::log(2.0) - u - torch::softplus(-2.0 * u));
  const torch::Tensor inside =
      -0.5 * z * z - torch::log(scale) - 0.5 * std::log(2.0 * M_PI) - log_det;
  const torch::Tensor left = torch::special::log_ndtr((-atanh_clip - loc) / scale) - log_width;
  const torch::Tensor right = torch::special::log_ndtr(-(atanh_clip - loc) / scale) - log_width;
  return torch::where(event <= -clip, left, torch::where(event >= clip, right, inside)).sum(-1);
}

TEST_F(TanhGaussianTorchTest, PolicyHeadMatchesSoftplusPlusMinScale) {
  const int batch = 7, a_dim = 3;
  Rng rng(1);
  std::vector<float> net_out = Random(batch * 2 * a_dim, rng, -4.0, 4.0);
  net_out[a_dim] = -40.0f;  // softplus far below zero: scale is kMinScale
  net_out[a_dim + 1] = 40.0f;
  std::vector<float> loc(batch * a_dim), scale(batch * a_dim);
  PolicyHeadForward(net_out.data(), batch, a_dim, loc.data(), scale.data());

  const torch::Tensor out = ToTorch(net_out.data(), {batch, 2 * a_dim}).requires_grad_();
  const torch::Tensor loc_t = out.slice(1, 0, a_dim);
  const torch::Tensor scale_t = torch::softplus(out.slice(1, a_dim, 2 * a_dim)) + double{kMinScale};
  ExpectClose(loc.data(), loc_t, kRel, "loc");
  ExpectClose(scale.data(), scale_t, kRel, "scale");

  const std::vector<float> d_loc = Random(batch * a_dim, rng, -1.0, 1.0);
  const std::vector<float> d_scale = Random(batch * a_dim, rng, -1.0, 1.0);
  ((loc_t * ToTorch(d_loc.data(), {batch, a_dim})).sum() +
   (scale_t * ToTorch(d_scale.data(), {batch, a_dim})).sum())
      .backward();
  const std::vector<float> prefill = Random(batch * 2 * a_dim, rng, -1.0, 1.0);
  std::vector<float> d_out = prefill;
  PolicyHeadBackward(net_out.data(), d_loc.data(), d_scale.data(), batch, a_dim, d_out.data());
  ExpectClose(d_out.data(), ToTorch(prefill.data(), {batch, 2 * a_dim}) + out.grad(), kRel,
              "d_net_out");
}

TEST_F(TanhGaussianTorchTest, SampleAndBackwardMatchAutograd) {
  const int n = 200;
  Rng rng(2);
  const std::vector<float> loc = Random(n, rng, -1.5, 1.5);
  const std::vector<float> scale = Random(n, rng, 0.01, 0.8);
  std::vector<float> noise(n);
  for (float& x : noise) x = static_cast<float>(rng.Normal());
  std::vector<float> action(n);
  TanhGaussianSample(loc.data(), scale.data(), noise.data(), n, action.data());

  const torch::Tensor loc_t = ToTorch(loc.data(), {n}).requires_grad_();
  const torch::Tensor scale_t = ToTorch(scale.data(), {n}).requires_grad_();
  const torch::Tensor action_t = torch::tanh(loc_t + scale_t * ToTorch(noise.data(), {n}));
  ExpectClose(action.data(), action_t, kRel, "action");

  const std::vector<float> d_action = Random(n, rng, -1.0, 1.0);
  (action_t * ToTorch(d_action.data(), {n})).sum().backward();
  const std::vector<float> prefill = Random(n, rng, -1.0, 1.0);
  std::vector<float> d_loc = prefill, d_scale = prefill;
  TanhGaussianSampleBackward(action.data(), noise.data(), d_action.data(), n, d_loc.data(),
                             d_scale.data());
  const torch::Tensor prefill_t = ToTorch(prefill.data(), {n});
  ExpectClose(d_loc.data(), prefill_t + loc_t.grad(), kRel, "d_loc");
  ExpectClose(d_scale.data(), prefill_t + scale_t.grad(), kRel, "d_scale");
}

// Rows mix the regimes: inside, just inside the clip, at +-0.999, at +-1, and tails with the
// mass on the same or the far side (the far case needs the asymptotic log-CDF).
TEST_F(TanhGaussianTorchTest, LogProbAndGradientsMatchAutograd) {
  const int a_dim = 2;
  std::vector<float> loc, scale, action;
  auto add = [&](float l, float s, float a) {
    loc.push_back(l);
    scale.push_back(s);
    action.push_back(a);
  };
  const float below = std::nextafter(kLogProbClip, 0.0f);
  add(0.1f, 0.5f, 0.3f), add(-0.7f, 1.3f, -0.8f);
  add(0.0f, 1.0f, 0.0f), add(2.0f, 0.2f, 0.95f);
  add(0.5f, 0.7f, below), add(-0.5f, 0.7f, -below);
  add(0.5f, 0.7f, kLogProbClip), add(-0.5f, 0.7f, -kLogProbClip);
  add(0.5f, 0.7f, 1.0f), add(-0.5f, 0.7f, -1.0f);
  add(4.0f, 0.3f, 1.0f), add(-4.0f, 0.3f, -1.0f);    // mass near the tail it is in
  add(-5.0f, 0.05f, 1.0f), add(5.0f, 0.05f, -1.0f);  // w ~ -176: asymptotic branch
  add(-1.0f, 0.5f, 1.0f), add(1.0f, 0.5f, -1.0f);    // w ~ -9.6: erfc branch
  add(3.0f, kMinScale, 0.99f), add(0.2f, kMinScale, 0.2f);
  add(10.0f, 0.1f, -1.0f), add(0.0f, 30.0f, 1.0f);
  // plus random rows inside.
  Rng rng(3);
  for (int i = 0; i < 40; ++i) {
    add(static_cast<float>(rng.Uniform(-2.0, 2.0)), static_cast<float>(rng.Uniform(0.05, 2.0)),
        static_cast<float>(rng.Uniform(-0.99, 0.99)));
  }
  const int batch = static_cast<int>(loc.size()) / a_dim;
  std::vector<float> lp(batch);
  TanhGaussianLogProb(loc.data(), scale.data(), action.data(), batch, a_dim, lp.data());

  const torch::Tensor loc_t = ToTorch(loc.data(), {batch, a_dim}).requires_grad_();
  const torch::Tensor scale_t = ToTorch(scale.data(), {batch, a_dim}).requires_grad_();
  const torch::Tensor action_t = ToTorch(action.data(), {batch, a_dim}).requires_grad_();
  const torch::Tensor lp_t = TorchLogProb(loc_t, scale_t, action_t);
  ASSERT_TRUE(torch::isfinite(lp_t).all().item<bool>());
  // per row, a relative check: the rows differ in magnitude by many orders.
  for (int b = 0; b < batch; ++b) {
    const double ref = lp_t[b].item<double>();
    EXPECT_NEAR(lp[b], ref, kRel * (1.0 + std::abs(ref))) << "row " << b;
  }

  const std::vector<float> d_lp = Random(batch, rng, -1.0, 1.0);
  (lp_t * ToTorch(d_lp.data(), {batch})).sum().backward();
  const int n = batch * a_dim;
  const std::vector<float> prefill = Random(n, rng, -1.0, 1.0);
  std::vector<float> d_loc = prefill, d_scale = prefill, d_action = prefill;
  TanhGaussianLogProbBackward(loc.data(), scale.data(), action.data(), d_lp.data(), batch, a_dim,
                              d_loc.data(), d_scale.data(), d_action.data());
  const torch::Tensor prefill_t = ToTorch(prefill.data(), {batch, a_dim});
  struct Grad {
    const char* name;
    const std::vector<float>* ours;
    torch::Tensor ref;
  };
  for (const Grad& g : {Grad{"d_loc", &d_loc, prefill_t + loc_t.grad()},
                        Grad{"d_scale", &d_scale, prefill_t + scale_t.grad()},
                        Grad{"d_action", &d_action, prefill_t + action_t.grad()}}) {
    ASSERT_TRUE(torch::isfinite(g.ref).all().item<bool>()) << g.name;
    const torch::Tensor flat = g.ref.reshape({-1});
    for (int i = 0; i < n; ++i) {
      const double ref = flat[i].item<double>();
      EXPECT_NEAR((*g.ours)[i], ref, kRel * (1.0 + std::abs(ref))) << g.name << " element " << i;
    }
  }
  // the action gradient is zero in the tails (rows 3.. of the fixed cases hold tail events).
  for (int i = 0; i < n; ++i) {
    if (std::abs(action[i]) >= kLogProbClip) {
      EXPECT_EQ(d_action[i], prefill[i]) << i;
    }
  }

  // nullptr outputs are skipped, the others still accumulate.
  std::vector<float> only_scale = prefill;
  TanhGaussianLogProbBackward(loc.data(), scale.data(), action.data(), d_lp.data(), batch, a_dim,
                              nullptr, only_scale.data(), nullptr);
  EXPECT_EQ(only_scale, d_scale);
}

}  // namespace
}  // namespace metapg
