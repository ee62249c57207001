#pragma once

// Generalized advantage estimation (Schulman et al. 2016) over a rollout of `envs`
// environments × `steps` steps, rows time-major (row t·envs + e is step t of environment e):
//   δ_t = r_t + γ·(1 − term_t)·V(s_t+1) − V(s_t)
//   A_t = δ_t + γλ·(1 − end_t)·A_t+1,   R_t = A_t + V(s_t)
// where V(s_t+1) is the value of the observation the step reached (for a truncated step, the
// episode's true last observation, not the next episode's first), term_t says s_t+1 is
// terminal and end_t says the episode ended at step t (terminated or truncated). So a
// truncation bootstraps and a termination does not, and neither lets an advantage run into
// the next episode. The last step of the rollout carries nothing from beyond it. Summed in
// double.

#include <cstdint>

namespace metapg {

struct GaeRollout {
  int steps = 0;
  int envs = 0;
  const float* rewards = nullptr;      // [steps·envs]
  const float* values = nullptr;       // V(s_t), recorded at rollout
  const float* next_values = nullptr;  // V(s_t+1)
  const uint8_t* terminated = nullptr;
  const uint8_t* episode_end = nullptr;
};

void ComputeGae(const GaeRollout& rollout, double gamma, double lambda, float* advantages,
                float* returns);

}  // namespace metapg
