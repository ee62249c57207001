#include "metapg/nn/polyak.h"

#include <gtest/gtest.h>

#include <vector>

namespace metapg {
namespace {

TEST(PolyakTest, MovesTheTargetTauOfTheWayToTheOnlineParameters) {
  const std::vector<float> online = {1.0f, -2.0f, 0.5f, 4.0f, 3.0f};
  std::vector<float> target = {0.0f, 2.0f, 0.5f, -4.0f, 1.0f};
  const std::vector<float> before = target;
  const float tau = 0.005f;
  PolyakUpdate(online.data(), target.data(), online.size(), tau);
  for (size_t i = 0; i < online.size(); ++i) {
    EXPECT_FLOAT_EQ(target[i], (1.0f - tau) * before[i] + tau * online[i]) << i;
  }
}

TEST(PolyakTest, TauOneCopiesAndTauZeroKeeps) {
  const std::vector<float> online = {1.0f, -2.0f, 7.0f};
  std::vector<float> target = {3.0f, 3.0f, 3.0f};
  PolyakUpdate(online.data(), target.data(), 3, 0.0f);
  EXPECT_EQ(target, std::vector<float>(3, 3.0f));
  PolyakUpdate(online.data(), target.data(), 3, 1.0f);
  EXPECT_EQ(target, online);
}

}  // namespace
}  // namespace metapg
