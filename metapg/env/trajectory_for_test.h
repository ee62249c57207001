#pragma once

// Test-only: a batch's whole record over a few episodes under random actions, so that two
// sources of one task (built-in, plugin, Python) can be compared to the bit.

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/env/registry.h"

namespace metapg::testing_util {

struct Trajectory {
  std::vector<float> obs, rewards;
  std::vector<uint8_t> faults, truncated, terminated;
};

// Random continuous actions (some outside [-1, 1] and some NaN, to cover the sanitizing) over
// `episodes` episodes of every instance; the batch is reset after each truncation.
inline Trajectory Roll(const std::string& name, std::vector<EnvInstanceConfig> instances,
                       int episodes, uint64_t action_seed) {
  auto env = MakeBatchedEnv(name, std::move(instances));
  const int n = env->num_instances();
  std::vector<float> obs(n * env->obs_dim()), actions(n), rewards(n);
  std::vector<uint8_t> faults(n), truncated(n), terminated(n);
  Rng rng(action_seed);
  Trajectory t;
  for (int e = 0; e < episodes; ++e) {
    env->ResetAll(obs.data());
    t.obs.insert(t.obs.end(), obs.begin(), obs.end());
    for (int s = 0; s < env->episode_length(); ++s) {
      for (float& a : actions) {
        a = rng.Bernoulli(0.01) ? NAN : static_cast<float>(rng.Uniform(-1.5, 1.5));
      }
      env->Step(actions.data(),
                {obs.data(), rewards.data(), faults.data(), truncated.data(), terminated.data()});
      t.obs.insert(t.obs.end(), obs.begin(), obs.end());
      t.rewards.insert(t.rewards.end(), rewards.begin(), rewards.end());
      t.faults.insert(t.faults.end(), faults.begin(), faults.end());
      t.truncated.insert(t.truncated.end(), truncated.begin(), truncated.end());
      t.terminated.insert(t.terminated.end(), terminated.begin(), terminated.end());
    }
  }
  return t;
}

}  // namespace metapg::testing_util
