#include "metapg/rl/normalizers.h"

#include <algorithm>
#include <cmath>

namespace metapg {
namespace {

constexpr double kEpsilon = 1e-8;  // Gymnasium's

}  // namespace

ObservationNormalizer::ObservationNormalizer(int obs_dim, double clip)
    : stats_(obs_dim),
      now_{.mean = stats_.mean(), .var = stats_.var(), .epsilon = kEpsilon, .clip = clip} {}

void ObservationNormalizer::UpdateAndNormalize(const float* obs, float* out) {
  stats_.Update(obs, 1);
  // same sizes: these copy without allocating
  now_.mean = stats_.mean();
  now_.var = stats_.var();
  NormalizeObservations(now_, obs, 1, out);
}

ObservationNormalization ObservationNormalizer::Frozen() const { return now_; }

RewardNormalizer::RewardNormalizer(int envs, double gamma, double clip)
    : returns_(envs, 0.0), gamma_(gamma), stats_(1), clip_(clip) {}

float RewardNormalizer::Normalize(int e, float reward, bool terminated) {
  double& g = returns_[e];
  g = g * gamma_ * (terminated ? 0.0 : 1.0) + reward;
  const double batch_var = 0.0;
  stats_.UpdateFromMoments(&g, &batch_var, 1.0);
  const double r = reward / std::sqrt(stats_.var()[0] + kEpsilon);
  return static_cast<float>(std::clamp(r, -clip_, clip_));
}

}  // namespace metapg
