#include "metapg/nn/categorical.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace metapg {
namespace {

TEST(CategoricalTest, SampleFrequenciesFollowTheProbabilities) {
  const int n = 3, draws = 30000;
  const std::vector<float> logits = {0.0f, std::log(2.0f), std::log(7.0f)};  // 0.1, 0.2, 0.7
  std::vector<float> log_probs(n);
  CategoricalLogSoftmax(logits.data(), 1, n, log_probs.data());
  std::vector<int> count(n, 0);
  for (int k = 0; k < draws; ++k) {
    const float u = (k + 0.5f) / draws;
    float index = -1.0f;
    CategoricalSample(log_probs.data(), &u, 1, n, &index);
    ASSERT_GE(index, 0.0f);
    ASSERT_LT(index, n);
    ++count[static_cast<int>(index)];
  }
  EXPECT_NEAR(count[0] / double{draws}, 0.1, 1e-3);
  EXPECT_NEAR(count[1] / double{draws}, 0.2, 1e-3);
  EXPECT_NEAR(count[2] / double{draws}, 0.7, 1e-3);
}

TEST(CategoricalTest, UniformNearOneStaysOnTheLastAction) {
  const std::vector<float> log_probs = {std::log(0.5f), std::log(0.5f)};
  const float u = UniformFromNormal(40.0f);  // Φ(40) rounds to 1 in double
  EXPECT_LT(u, 1.0f);
  float index = -1.0f;
  CategoricalSample(log_probs.data(), &u, 1, 2, &index);
  EXPECT_EQ(index, 1.0f);
  EXPECT_NEAR(UniformFromNormal(0.0f), 0.5f, 1e-7);
  EXPECT_NEAR(UniformFromNormal(-1.0f), 0.158655f, 1e-6);
}

TEST(CategoricalTest, ModeTakesTheFirstMaximum) {
  const std::vector<float> scores = {1.0f, 3.0f, 3.0f, -2.0f, -1.0f, -5.0f};
  std::vector<float> index(2);
  CategoricalMode(scores.data(), 2, 3, index.data());
  EXPECT_EQ(index[0], 1.0f);
  EXPECT_EQ(index[1], 1.0f);
}

}  // namespace
}  // namespace metapg
