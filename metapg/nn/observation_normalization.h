#pragma once

// A fixed affine map of observations, then a clip: x' = clip((x − mean)/√(var + ε), ±clip),
// per observation dimension (Gymnasium's NormalizeObservation followed by CleanRL's clip to
// ±10, FACTS §10.D). The rollout trainer keeps running statistics while it trains
// (metapg/rl/running_mean_std.h) and hands the agent the last ones, frozen, so that
// evaluation sees observations on the scale the policy learned on.

#include <vector>

namespace metapg {

struct ObservationNormalization {
  std::vector<double> mean;  // [obs_dim]; empty: the identity
  std::vector<double> var;   // [obs_dim]
  double epsilon = 1e-8;
  double clip = 10.0;
  bool enabled() const { return !mean.empty(); }
};

// out [batch, obs_dim] = the normalized obs; obs_dim must be mean.size().
void NormalizeObservations(const ObservationNormalization& n, const float* obs, int batch,
                           float* out);

}  // namespace metapg
