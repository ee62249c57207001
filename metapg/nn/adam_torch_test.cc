// Our fused Adam against torch::optim::Adam (LibTorch) over 100 steps of a fixed gradient
// sequence, in float as both run in training.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/nn/adam.h"

namespace metapg {
namespace {

// Largest |ours − torch| / (|torch| + max |torch|): relative, with a floor at the buffer's
// scale, since an entry that crossed zero (or a moment that is a sum of cancelling terms)
// carries the rounding of its larger past values.
double MaxScaledError(const std::vector<float>& ours, const torch::Tensor& theirs) {
  const torch::Tensor t = theirs.detach().contiguous();
  const float* r = t.data_ptr<float>();
  double scale = 0.0;
  for (size_t i = 0; i < ours.size(); ++i) scale = std::max(scale, std::abs(double{r[i]}));
  double worst = 0.0;
  for (size_t i = 0; i < ours.size(); ++i) {
    worst = std::max(worst, std::abs(ours[i] - double{r[i]}) / (std::abs(double{r[i]}) + scale));
  }
  return worst;
}

void CheckAgainstTorch(const AdamOptions& o, uint64_t seed) {
  torch::set_num_threads(1);
  const int n = 4096, steps = 100;
  Rng rng(seed);
  std::vector<float> params(n);
  for (float& x : params) x = static_cast<float>(rng.Uniform(-1, 1));
  torch::Tensor p = torch::from_blob(params.data(), {n}, torch::kFloat32).clone();
  p.set_requires_grad(true);
  torch::optim::Adam torch_adam(
      {p}, torch::optim::AdamOptions(o.learning_rate).betas({o.beta1, o.beta2}).eps(o.epsilon));
  Adam adam(n, o);
  std::vector<float> grads(n);
  for (int step = 0; step < steps; ++step) {
    // gradients of mixed scale and sign, some exactly zero, like a real network's.
    for (int i = 0; i < n; ++i) {
      grads[i] =
          i % 97 == 0 ? 0.0f : static_cast<float>(rng.Normal() * std::exp(rng.Uniform(-6, 2)));
    }
    adam.Step(params.data(), grads.data());
    p.mutable_grad() = torch::from_blob(grads.data(), {n}, torch::kFloat32).clone();
    torch_adam.step();
  }
  EXPECT_EQ(adam.step_count(), steps);
  EXPECT_LT(MaxScaledError(params, p), 1e-6) << "parameters after " << steps << " steps";
  // both moments agree too.
  auto& state = static_cast<torch::optim::AdamParamState&>(
      *torch_adam.state().at(c10::guts::to_string(p.unsafeGetTensorImpl())));
  std::vector<float> m(adam.first_moment(), adam.first_moment() + n);
  std::vector<float> v(adam.second_moment(), adam.second_moment() + n);
  EXPECT_LT(MaxScaledError(m, state.exp_avg()), 1e-6) << "first moment";
  EXPECT_LT(MaxScaledError(v, state.exp_avg_sq()), 1e-6) << "second moment";
}

TEST(AdamTorchTest, HundredStepsMatchTorchOptimAdamWithDefaults) { CheckAgainstTorch({}, 1); }

TEST(AdamTorchTest, HundredStepsMatchTorchOptimAdamWithOtherSettings) {
  CheckAgainstTorch({.learning_rate = 1e-2f, .beta1 = 0.5f, .beta2 = 0.99f, .epsilon = 1e-4f}, 2);
}

}  // namespace
}  // namespace metapg
