#pragma once

// A fixed sequence of random minibatches for learner tests: states and next states uniform in
// [-2, 2], actions in [-1, 1], rewards in [0, 1], drawn batch by batch from one seed.

#include <cstdint>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/rl/learner.h"

namespace metapg::testing_util {

struct MinibatchesForTest {
  std::vector<std::vector<float>> s, a, r, s1;

  MinibatchesForTest(int count, int batch, int obs, int action, uint64_t seed) {
    Rng rng(seed);
    auto fill = [&](size_t n, double lo, double hi) {
      std::vector<float> v(n);
      for (float& x : v) x = static_cast<float>(rng.Uniform(lo, hi));
      return v;
    };
    for (int i = 0; i < count; ++i) {
      s.push_back(fill(static_cast<size_t>(batch) * obs, -2, 2));
      a.push_back(fill(static_cast<size_t>(batch) * action, -1, 1));
      r.push_back(fill(batch, 0, 1));
      s1.push_back(fill(static_cast<size_t>(batch) * obs, -2, 2));
    }
  }

  // The learner's update on minibatch i (cycling through them).
  UpdateResult Update(Learner& learner, int i, NoiseSource& noise) const {
    const size_t k = i % s.size();
    return learner.Update(s[k].data(), a[k].data(), r[k].data(), s1[k].data(), noise);
  }
};

}  // namespace metapg::testing_util
