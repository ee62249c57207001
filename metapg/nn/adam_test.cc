#include "metapg/nn/adam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "metapg/nn/polyak.h"

namespace metapg {
namespace {

TEST(AdamTest, FirstStepMovesEachParameterByTheLearningRateAgainstItsGradient) {
  // at t = 1, m̂ = g and v̂ = g², so the step is lr·g / (|g| + ε).
  Adam adam(3, {.learning_rate = 0.1f});
  std::vector<float> p = {1.0f, 2.0f, 3.0f}, g = {0.5f, -4.0f, 0.0f};
  EXPECT_TRUE(adam.Step(p.data(), g.data()));
  EXPECT_NEAR(p[0], 0.9f, 1e-6);
  EXPECT_NEAR(p[1], 2.1f, 1e-6);
  EXPECT_EQ(p[2], 3.0f);
  EXPECT_EQ(adam.step_count(), 1);
}

TEST(AdamTest, MatchesTheTextbookUpdateOverSeveralSteps) {
  const AdamOptions o{.learning_rate = 0.01f, .beta1 = 0.8f, .beta2 = 0.9f, .epsilon = 1e-3f};
  Adam adam(1, o);
  float p = 0.5f;
  double pd = 0.5, m = 0.0, v = 0.0;
  for (int t = 1; t <= 20; ++t) {
    const float g = std::sin(static_cast<float>(t));
    adam.Step(&p, &g);
    m = o.beta1 * m + (1 - o.beta1) * g;
    v = o.beta2 * v + (1 - o.beta2) * static_cast<double>(g) * g;
    const double m_hat = m / (1 - std::pow(o.beta1, t)), v_hat = v / (1 - std::pow(o.beta2, t));
    pd -= o.learning_rate * m_hat / (std::sqrt(v_hat) + o.epsilon);
  }
  EXPECT_NEAR(p, pd, 1e-6);
}

TEST(AdamTest, ReportsANonFiniteParameterAfterTheStep) {
  Adam adam(4);
  std::vector<float> p = {0.0f, 1.0f, std::numeric_limits<float>::infinity(), 2.0f};
  const std::vector<float> g(4, 1.0f);
  EXPECT_FALSE(adam.Step(p.data(), g.data()));
  p[2] = 0.0f;
  EXPECT_TRUE(adam.Step(p.data(), g.data()));
  const std::vector<float> nan_grad(4, std::numeric_limits<float>::quiet_NaN());
  EXPECT_FALSE(adam.Step(p.data(), nan_grad.data()));
}

}  // namespace
// The step that also writes bf16 copies gives the plain step's floats bit for bit, chunked over
// a buffer that is not a multiple of the chunk, and its copies are the parameters' and target's
// bf16 rounding; a NaN among the parameters is still reported.
TEST(AdamTest, TheStepWritingBf16CopiesIsThePlainStepAndRoundsWhatItWrote) {
  const size_t n = 2 * 1024 + 77;
  std::vector<float> p(n), g(n), t(n);
  for (size_t i = 0; i < n; ++i) {
    p[i] = std::sin(0.37f * i);
    t[i] = std::cos(0.11f * i);
  }
  std::vector<float> p_plain = p, t_plain = t;
  Adam adam(n, {.learning_rate = 0.01f}), plain(n, {.learning_rate = 0.01f});
  std::vector<Bf16> p_bf16(n), t_bf16(n);
  for (int step = 0; step < 4; ++step) {
    for (size_t i = 0; i < n; ++i) g[i] = std::sin(0.05f * i + step) * (i % 7 == 0 ? 1e-30f : 1.0f);
    const bool with_target = step % 2 == 1;
    ASSERT_TRUE(adam.Step(p.data(), g.data(), with_target ? t.data() : nullptr, 0.3f, p_bf16.data(),
                          t_bf16.data()));
    ASSERT_TRUE(plain.Step(p_plain.data(), g.data(), with_target ? t_plain.data() : nullptr, 0.3f));
    ASSERT_EQ(p, p_plain) << "step " << step;
    ASSERT_EQ(t, t_plain) << "step " << step;
    for (size_t i = 0; i < n; ++i) {
      ASSERT_EQ(p_bf16[i], RoundToBf16(p[i])) << "step " << step << " entry " << i;
      if (with_target) ASSERT_EQ(t_bf16[i], RoundToBf16(t[i])) << "step " << step << " " << i;
    }
  }
  ASSERT_EQ(std::vector<float>(adam.first_moment(), adam.first_moment() + n),
            std::vector<float>(plain.first_moment(), plain.first_moment() + n));
  p[n - 1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(adam.Step(p.data(), g.data(), nullptr, 0.0f, p_bf16.data(), nullptr));
  EXPECT_TRUE(std::isnan(Bf16ToFloat(p_bf16[n - 1])));
}

}  // namespace metapg
