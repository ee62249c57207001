#pragma once

// CleanRL ppo_continuous_action.py's observation and reward wrappers (FACTS §10.D), for the
// rollout trainer: Gymnasium's NormalizeObservation and NormalizeReward(γ), each followed by
// a clip to ±10. One normalizer serves all of a rollout's environments (CleanRL wraps each of
// its environments separately; its default is one), updated environment by environment in
// index order, so a seed gives the same statistics on any machine.

#include <vector>

#include "metapg/nn/observation_normalization.h"
#include "metapg/rl/running_mean_std.h"

namespace metapg {

// Each observation the environment returns (after a step or a reset) first updates the
// running statistics, then is normalized with them: (x − mean)/√(var + 1e-8), clipped.
class ObservationNormalizer {
 public:
  explicit ObservationNormalizer(int obs_dim, double clip = 10.0);
  // obs [obs_dim] -> out [obs_dim]; obs and out may be the same.
  void UpdateAndNormalize(const float* obs, float* out);
  // The statistics as they are now, for acting outside training (Agent::Act).
  ObservationNormalization Frozen() const;

 private:
  RunningMeanStd stats_;
  ObservationNormalization now_;  // stats_ as a normalization, refreshed per update
};

// Scales each environment's reward by the running standard deviation of its discounted
// return: G ← γ·G·(1 − terminated) + r (G carries on through a truncation, as Gymnasium's
// wrapper does, which resets it at terminations only), the statistics updated with G, then
// r/√(var + 1e-8), clipped. The mean is not subtracted.
class RewardNormalizer {
 public:
  RewardNormalizer(int envs, double gamma, double clip = 10.0);
  // The normalized reward of environment e's step.
  float Normalize(int e, float reward, bool terminated);
  double var() const { return stats_.var()[0]; }

 private:
  std::vector<double> returns_;
  double gamma_;
  RunningMeanStd stats_;
  double clip_;
};

}  // namespace metapg
