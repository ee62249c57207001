#include "metapg/rl/normalizers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace metapg {
namespace {

TEST(ObservationNormalizerTest, UpdatesThenNormalizesAndClips) {
  ObservationNormalizer n(2, /*clip=*/10.0);
  float a[2] = {4.0f, -1.0f}, out[2];
  n.UpdateAndNormalize(a, out);
  // after one row: mean x/1.0001, var (1e-4 + x²·1e-4/1.0001)/1.0001 per dim, so the first
  // observation maps to (x − mean)/√var ≈ ±0.0001·x/√(1e-4 + 1e-4·x²)
  for (int j = 0; j < 2; ++j) {
    const double x = a[j], c = 1.0001;
    const double mean = x / c, var = (1e-4 + x * x * 1e-4 / c) / c;
    EXPECT_NEAR(out[j], (x - mean) / std::sqrt(var + 1e-8), 1e-6);
  }
  for (int i = 0; i < 50; ++i) {
    float b[2] = {static_cast<float>(i % 2), static_cast<float>(i % 3)};
    n.UpdateAndNormalize(b, b);
  }
  // frozen: the statistics as they are, applied without updating them; far outside what it
  // has seen is clipped to ±10
  const ObservationNormalization frozen = n.Frozen();
  ASSERT_EQ(frozen.mean.size(), 2u);
  float far[2] = {1e3f, -1e3f};
  NormalizeObservations(frozen, far, 1, far);
  EXPECT_FLOAT_EQ(far[0], 10.0f);
  EXPECT_FLOAT_EQ(far[1], -10.0f);
  float c[2] = {0.5f, 0.5f}, c1[2], c2[2];
  NormalizeObservations(frozen, c, 1, c1);
  NormalizeObservations(frozen, c, 1, c2);
  EXPECT_EQ(c1[0], c2[0]);
  EXPECT_NEAR(c1[0], (0.5 - frozen.mean[0]) / std::sqrt(frozen.var[0] + 1e-8), 1e-6);
}

TEST(RewardNormalizerTest, ScalesByTheStdOfTheDiscountedReturnResetAtTerminations) {
  const double gamma = 0.5;
  RewardNormalizer n(/*envs=*/1, gamma);
  // hand-computed: G1 = 2, G2 = 0.5·2 + 2 = 3, then a termination: G3 = 0 + 2 (reset first,
  // as Gymnasium multiplies by 1 − terminated before adding)
  double mean = 0.0, var = 1.0, count = 1e-4;
  auto merge = [&](double g) {
    const double total = count + 1.0, delta = g - mean;
    var = (var * count + delta * delta * count / total) / total;
    mean += delta / total;
    count = total;
  };
  const bool terminated[] = {false, false, true, false};
  const double expected_g[] = {2.0, 3.0, 2.0, 3.0};
  for (int t = 0; t < 4; ++t) {
    merge(expected_g[t]);
    const float r = n.Normalize(0, 2.0f, terminated[t]);
    EXPECT_NEAR(r, std::min(10.0, 2.0 / std::sqrt(var + 1e-8)), 1e-5) << t;
  }
  EXPECT_NEAR(n.var(), var, 1e-12);
}

TEST(RewardNormalizerTest, ClipsAndKeepsOneReturnPerEnvironment) {
  RewardNormalizer n(/*envs=*/2, 0.99, /*clip=*/10.0);
  // the first reward is divided by √(≈1e-4·G²/…): tiny variance, so it is clipped
  EXPECT_FLOAT_EQ(n.Normalize(0, 5.0f, false), 10.0f);
  // one set of statistics, one return per environment: environment 1's G is −5, not
  // 0.99·5 − 5 (hand-computed merge of 5 and then −5 into the prior)
  const double c1 = 1.0001, m1 = 5.0 / c1, v1 = (1e-4 + 25e-4 / c1) / c1;
  const double delta = -5.0 - m1, v2 = (v1 * c1 + delta * delta * c1 / (c1 + 1)) / (c1 + 1);
  EXPECT_NEAR(n.Normalize(1, -5.0f, false), -5.0 / std::sqrt(v2 + 1e-8), 1e-5);
  // environment 1's return did not pick up environment 0's: a second environment fed the
  // same stream gives the same normalized rewards as the first
  RewardNormalizer a(1, 0.99), b(2, 0.99);
  for (int t = 0; t < 20; ++t) {
    const float r = static_cast<float>(t % 5) - 2.0f;
    const float x = a.Normalize(0, r, t == 9);
    const float y = b.Normalize(1, r, t == 9);
    EXPECT_EQ(x, y) << t;
  }
}

}  // namespace
}  // namespace metapg
