#include "metapg/nn/tanh_gaussian.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "metapg/core/rng.h"

namespace metapg {
namespace {

// The density over [-1, 1] that log_prob defines for A = 1: exp(log_prob) inside the clip,
// and the average tail density on the two intervals of width 0.001.
struct Density {
  std::vector<float> grid;  // float actions strictly inside the clip, increasing
  std::vector<double> p;    // density at grid
  double left_tail_density = 0.0;
  double right_tail_density = 0.0;
};

Density Tabulate(float loc, float scale, int points) {
  Density d;
  for (int i = 0; i < points; ++i) {
    const float a = -kLogProbClip + 2.0f * kLogProbClip * (i + 0.5f) / points;
    if (a > -kLogProbClip && a < kLogProbClip) d.grid.push_back(a);
  }
  const int n = static_cast<int>(d.grid.size());
  std::vector<float> locs(n, loc), scales(n, scale), lp(n);
  TanhGaussianLogProb(locs.data(), scales.data(), d.grid.data(), n, 1, lp.data());
  for (float v : lp) d.p.push_back(std::exp(static_cast<double>(v)));
  const float ends[2] = {-1.0f, 1.0f};
  float tail_lp[2];
  TanhGaussianLogProb(locs.data(), scales.data(), ends, 2, 1, tail_lp);
  d.left_tail_density = std::exp(static_cast<double>(tail_lp[0]));
  d.right_tail_density = std::exp(static_cast<double>(tail_lp[1]));
  return d;
}

// Integral of f(density) over the inside by the trapezoid rule on the float grid (midpoint
// extension to the clip at the ends), plus the tails of width 1 - 0.999.
template <typename F>
double Integrate(const Density& d, F f) {
  const double clip = kLogProbClip;
  double total = 0.0;
  const size_t n = d.grid.size();
  for (size_t i = 0; i + 1 < n; ++i) {
    total += 0.5 * (f(d.p[i]) + f(d.p[i + 1])) * (double{d.grid[i + 1]} - d.grid[i]);
  }
  total += f(d.p.front()) * (double{d.grid.front()} + clip);
  total += f(d.p.back()) * (clip - d.grid.back());
  const double width = 1.0 - clip;
  total += width * (f(d.left_tail_density) + f(d.right_tail_density));
  return total;
}

struct Params {
  float loc;
  float scale;
};

class TanhGaussianDensityTest : public ::testing::TestWithParam<Params> {};

TEST_P(TanhGaussianDensityTest, IntegratesToOne) {
  const auto [loc, scale] = GetParam();
  const Density d = Tabulate(loc, scale, 400000);
  EXPECT_NEAR(Integrate(d, [](double p) { return p; }), 1.0, 2e-3);
}

// The mean of -log_prob over reparameterized samples estimates the entropy of the density
// log_prob defines; compare with its numerical integral.
TEST_P(TanhGaussianDensityTest, MonteCarloEntropyMatchesIntegral) {
  const auto [loc, scale] = GetParam();
  const Density d = Tabulate(loc, scale, 400000);
  const double entropy = Integrate(d, [](double p) { return p > 0.0 ? -p * std::log(p) : 0.0; });

  const int n = 200000;
  Rng rng(99);
  std::vector<float> noise(n), locs(n, loc), scales(n, scale), action(n), lp(n);
  for (float& x : noise) x = static_cast<float>(rng.Normal());
  TanhGaussianSample(locs.data(), scales.data(), noise.data(), n, action.data());
  TanhGaussianLogProb(locs.data(), scales.data(), action.data(), n, 1, lp.data());
  double sum = 0.0, sum_sq = 0.0;
  for (float v : lp) {
    sum += -v;
    sum_sq += double{v} * v;
  }
  const double mean = sum / n;
  const double se = std::sqrt((sum_sq / n - mean * mean) / n);
  EXPECT_NEAR(mean, entropy, 5.0 * se + 2e-3) << "se " << se;
}

INSTANTIATE_TEST_SUITE_P(LocScale, TanhGaussianDensityTest,
                         ::testing::Values(Params{0.0f, 1.0f}, Params{0.3f, 0.8f},
                                           Params{-1.2f, 0.4f}, Params{2.5f, 1.0f}));

TEST(TanhGaussianTest, FiniteAtExtremes) {
  const float big = 1e6f;
  const std::vector<float> loc = {big, -big, big, -big, 0.0f, 0.0f, 3.0f, -3.0f};
  const std::vector<float> scale = {kMinScale, kMinScale, kMinScale, kMinScale,
                                    kMinScale, 1e4f,      kMinScale, kMinScale};
  const std::vector<float> action = {1.0f, -1.0f, -1.0f, 1.0f, 0.9989f, -0.9999f, 1.0f, -1.0f};
  const int n = static_cast<int>(loc.size());
  std::vector<float> lp(n), d_loc(n, 0.0f), d_scale(n, 0.0f), d_action(n, 0.0f);
  const std::vector<float> ones(n, 1.0f);
  TanhGaussianLogProb(loc.data(), scale.data(), action.data(), n, 1, lp.data());
  TanhGaussianLogProbBackward(loc.data(), scale.data(), action.data(), ones.data(), n, 1,
                              d_loc.data(), d_scale.data(), d_action.data());
  for (int i = 0; i < n; ++i) {
    EXPECT_TRUE(std::isfinite(lp[i])) << i << ": " << lp[i];
    EXPECT_TRUE(std::isfinite(d_loc[i])) << i;
    EXPECT_TRUE(std::isfinite(d_scale[i])) << i;
    EXPECT_TRUE(std::isfinite(d_action[i])) << i;
  }
  // a tail on the side the mass is on has log-probability near log(1 / 0.001).
  EXPECT_NEAR(lp[0], std::log(1000.0), 1e-4);
  EXPECT_NEAR(lp[1], std::log(1000.0), 1e-4);
  EXPECT_LT(lp[2], -1e10f);  // mass far on the other side
}

TEST(TanhGaussianTest, ModeIsTanhOfLoc) {
  const std::vector<float> loc = {-30.0f, -0.5f, 0.0f, 0.7f, 30.0f};
  std::vector<float> action(loc.size());
  TanhGaussianMode(loc.data(), static_cast<int>(loc.size()), action.data());
  for (size_t i = 0; i < loc.size(); ++i) EXPECT_FLOAT_EQ(action[i], std::tanh(loc[i]));
}

TEST(TanhGaussianTest, LogProbSumsOverActionDims) {
  const std::vector<float> loc = {0.1f, -0.4f, 0.2f}, scale = {0.5f, 1.2f, 0.05f};
  const std::vector<float> action = {0.3f, -0.9995f, 0.999f};
  float joint;
  TanhGaussianLogProb(loc.data(), scale.data(), action.data(), 1, 3, &joint);
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    float single;
    TanhGaussianLogProb(&loc[i], &scale[i], &action[i], 1, 1, &single);
    sum += single;
  }
  EXPECT_NEAR(joint, sum, 1e-5 * std::abs(sum));
}

}  // namespace
}  // namespace metapg
