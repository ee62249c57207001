#include "metapg/rl/gae.h"

namespace metapg {

void ComputeGae(const GaeRollout& r, double gamma, double lambda, float* advantages,
                float* returns) {
  for (int e = 0; e < r.envs; ++e) {
    double carry = 0.0;  // A_t+1, zero past the rollout's end and across episode ends
    for (int t = r.steps - 1; t >= 0; --t) {
      const int i = t * r.envs + e;
      const double bootstrap = r.terminated[i] ? 0.0 : gamma * r.next_values[i];
      const double delta = r.rewards[i] + bootstrap - r.values[i];
      carry = delta + (r.episode_end[i] ? 0.0 : gamma * lambda * carry);
      advantages[i] = static_cast<float>(carry);
      returns[i] = static_cast<float>(carry + r.values[i]);
    }
  }
}

}  // namespace metapg
