#include "metapg/nn/gaussian.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace metapg {
namespace {

TEST(GaussianTest, LogProbOfTheMeanAtUnitScaleIsMinusHalfLogTwoPiPerDim) {
  const std::vector<float> loc = {0.5f, -2.0f}, scale = {1.0f, 1.0f};
  float lp = 0.0f;
  GaussianLogProb(loc.data(), scale.data(), loc.data(), 1, 2, &lp);
  EXPECT_NEAR(lp, -std::log(2.0 * M_PI), 1e-6);
  // one σ away in one dim: −½ more; σ = e in the other: −1 more
  const std::vector<float> scale2 = {1.0f, static_cast<float>(std::exp(1.0))};
  const std::vector<float> a = {1.5f, -2.0f};
  GaussianLogProb(loc.data(), scale2.data(), a.data(), 1, 2, &lp);
  EXPECT_NEAR(lp, -std::log(2.0 * M_PI) - 0.5 - 1.0, 1e-6);
}

TEST(GaussianTest, ClipToActionBoundsClipsOnlyOutsideMinusOneOne) {
  const std::vector<float> a = {-3.0f, -1.0f, 0.25f, 1.0f, 7.5f};
  std::vector<float> out(a.size());
  ClipToActionBounds(a.data(), static_cast<int>(a.size()), out.data());
  EXPECT_EQ(out, (std::vector<float>{-1.0f, -1.0f, 0.25f, 1.0f, 1.0f}));
}

TEST(GaussianTest, EntropyAtLogStdZeroIsHalfLogTwoPiEPerDim) {
  const std::vector<float> log_std = {0.0f, 0.0f, 0.0f};
  EXPECT_NEAR(GaussianEntropy(log_std.data(), 3), 3 * 0.5 * std::log(2.0 * M_PI * M_E), 1e-12);
}

}  // namespace
}  // namespace metapg
