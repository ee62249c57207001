#include "metapg/nn/adam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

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
}  // namespace metapg
