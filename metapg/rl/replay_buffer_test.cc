#include "metapg/rl/replay_buffer.h"

#include <gtest/gtest.h>

#include <set>

namespace metapg {
namespace {

TEST(ReplayBufferTest, StoresTransitionsAndWrapsAround) {
  ReplayBuffer buffer(3, 2, 1);
  for (int i = 0; i < 5; ++i) {
    const float s[2] = {float(i), float(i) + 0.5f}, a[1] = {float(-i)}, s1[2] = {float(i + 1), 0};
    buffer.Add(s, a, 10.0f * i, s1);
  }
  EXPECT_EQ(buffer.size(), 3);
  // only transitions 2, 3, 4 remain; every sample is one of them, consistent across fields.
  Rng rng(1);
  std::set<int> seen;
  float s[2 * 50], a[50], r[50], s1[2 * 50];
  buffer.Sample(50, rng, s, a, r, s1);
  for (int b = 0; b < 50; ++b) {
    const int i = static_cast<int>(s[2 * b]);
    EXPECT_GE(i, 2);
    EXPECT_EQ(s[2 * b + 1], i + 0.5f);
    EXPECT_EQ(a[b], -i);
    EXPECT_EQ(r[b], 10.0f * i);
    EXPECT_EQ(s1[2 * b], i + 1);
    seen.insert(i);
  }
  EXPECT_EQ(seen.size(), 3u);
}

TEST(ReplayBufferTest, SamplingIsDeterministicForASeed) {
  ReplayBuffer buffer(100, 1, 1);
  for (int i = 0; i < 100; ++i) {
    const float x = static_cast<float>(i);
    buffer.Add(&x, &x, x, &x);
  }
  float s1[8], s2[8], a[8], r[8], n[8];
  Rng rng1(7), rng2(7);
  buffer.Sample(8, rng1, s1, a, r, n);
  buffer.Sample(8, rng2, s2, a, r, n);
  for (int b = 0; b < 8; ++b) EXPECT_EQ(s1[b], s2[b]);
}

TEST(ReplayBufferTest, StoresAndSamplesDonesWithTheirTransitions) {
  ReplayBuffer buffer(4, 1, 1);
  for (int i = 0; i < 6; ++i) {  // transitions 2..5 remain; the odd ones end in a terminal state
    const float x = static_cast<float>(i);
    buffer.Add(&x, &x, x, &x, /*done=*/i % 2 == 1);
  }
  float s[64], a[64], r[64], s1[64], d[64];
  Rng rng(3);
  buffer.Sample(64, rng, s, a, r, s1, d);
  std::set<int> terminal, not_terminal;
  for (int b = 0; b < 64; ++b) {
    const int i = static_cast<int>(s[b]);
    EXPECT_EQ(d[b], i % 2 == 1 ? 1.0f : 0.0f) << "transition " << i;
    (d[b] == 1.0f ? terminal : not_terminal).insert(i);
  }
  EXPECT_EQ(terminal, (std::set<int>{3, 5}));
  EXPECT_EQ(not_terminal, (std::set<int>{2, 4}));

  // the draws are the same with or without dones, and a plain Add stores done = 0
  float s_without[64];
  Rng same(3);
  buffer.Sample(64, same, s_without, a, r, s1);
  for (int b = 0; b < 64; ++b) EXPECT_EQ(s_without[b], s[b]);
  const float x = 9.0f;
  for (int k = 0; k < 4; ++k) buffer.Add(&x, &x, x, &x);
  buffer.Sample(16, rng, s, a, r, s1, d);
  for (int b = 0; b < 16; ++b) EXPECT_EQ(d[b], 0.0f);
}

}  // namespace
}  // namespace metapg
