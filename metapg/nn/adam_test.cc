#include "metapg/nn/adam.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "metapg/core/rng.h"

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

// kEstimate against kIeee, step by step. The parameters do not feed the moments, so two Adams
// given the same gradients hold the same moments; starting each step from p = 0 makes the
// parameter the rounded step itself, which the two arithmetics then give side by side.
TEST(AdamTest, EstimatedReciprocalsGiveTheSameMomentsAndTheStepWithinAFewRoundings) {
  if (!__builtin_cpu_supports("avx512f")) GTEST_SKIP() << "kEstimate is kIeee without AVX-512";
  const int n = 1000;  // not a multiple of the 16 lanes: the masked tail runs too
  const AdamOptions ieee{.learning_rate = 1e-3f};
  AdamOptions estimate = ieee;
  estimate.arithmetic = AdamArithmetic::kEstimate;
  Adam a(n, ieee), b(n, estimate);
  Rng rng(7);
  std::vector<float> g(n), pa(n), pb(n);
  double worst = 0.0;
  for (int step = 0; step < 300; ++step) {
    // mixed scales, some gradients exactly zero throughout (v = 0: a dead unit's weight).
    for (int i = 0; i < n; ++i) {
      g[i] = i % 61 == 0 ? 0.0f : static_cast<float>(rng.Normal() * std::exp(rng.Uniform(-12, 4)));
    }
    std::fill(pa.begin(), pa.end(), 0.0f);
    std::fill(pb.begin(), pb.end(), 0.0f);
    ASSERT_TRUE(a.Step(pa.data(), g.data()));
    ASSERT_TRUE(b.Step(pb.data(), g.data()));
    ASSERT_EQ(0, std::memcmp(a.first_moment(), b.first_moment(), n * sizeof(float)));
    ASSERT_EQ(0, std::memcmp(a.second_moment(), b.second_moment(), n * sizeof(float)));
    for (int i = 0; i < n; ++i) {
      if (i % 61 == 0) {
        ASSERT_EQ(pb[i], 0.0f) << "a parameter whose gradient was always 0 must not move";
        continue;
      }
      worst = std::max(worst, std::abs(double{pb[i]} - pa[i]) / std::abs(double{pa[i]}));
    }
  }
  // Each refined estimate is within ~(3/2)·(2^-14)² + 2 roundings ≈ 3·2^-24 of its exact
  // value (vrsqrt14ps and vrcp14ps are accurate to 2^-14); with the kIeee side's own 4
  // roundings that is ≤ 10·2^-24 ≈ 6e-7 of the step (measured: 7.2·2^-24).
  EXPECT_LT(worst, 10.0 * std::ldexp(1.0, -24));
  EXPECT_GT(worst, 0.0) << "the two arithmetics were expected to differ somewhere";
}

// After a blow-up (a gradient whose square overflows, an inf or NaN gradient, a denormal one
// without DAZ) kEstimate takes kIeee's formula, so both report the same outcome.
TEST(AdamTest, EstimatedReciprocalsReportBlowUpsAsTheIeeeArithmeticDoes) {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  AdamOptions estimate;
  estimate.arithmetic = AdamArithmetic::kEstimate;
  // g² overflows for 1e20 and 3e25: v = inf, m finite, so the step is m/inf = 0 and the
  // parameter stays finite; inf and NaN gradients make it NaN; a denormal one is an ordinary
  // tiny step.
  struct Case {
    float gradient;
    bool finite;
  };
  for (const Case c : {Case{1e20f, true}, Case{-3e25f, true}, Case{inf, false}, Case{nan, false},
                       Case{1e-40f, true}}) {
    SCOPED_TRACE(c.gradient);
    Adam a(20, {}), b(20, estimate);
    std::vector<float> g(20, 0.25f), pa(20, 1.0f), pb(20, 1.0f);
    g[17] = c.gradient;
    EXPECT_EQ(a.Step(pa.data(), g.data()), c.finite);
    EXPECT_EQ(b.Step(pb.data(), g.data()), c.finite);
    if (c.finite) {
      EXPECT_EQ(pb[17], pa[17]);  // the IEEE formula, the same number
    }
    EXPECT_NEAR(pb[3], pa[3], 1e-6f);         // the vector's other lanes still step
  }
}

}  // namespace
}  // namespace metapg
