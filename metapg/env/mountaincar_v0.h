#pragma once

// Gymnasium's MountainCar-v0 (gymnasium/envs/classic_control/mountain_car.py, MountainCarEnv,
// at commit 3f0476a8cc; the TimeLimit of 200 steps from gymnasium/envs/__init__.py). Three
// actions: accelerate left, do nothing, accelerate right. Per step: v += (a - 1) force -
// cos(3 p) gravity, v clipped to +-0.07, p += v, p clipped to [-1.2, 0.6], and v = 0 when the
// car sits at the left wall moving left. Reward -1 per step; the episode terminates when
// p >= 0.5 and v >= 0. The state is the observation, [p, v], in float.
//
// Parameters: force and gravity, Gymnasium's `force` (0.001) and `gravity` (0.0025).

#include <memory>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/env/classic_control_env.h"
#include "metapg/env/perturbation.h"

namespace metapg {

struct MountainCarV0State {
  double position = 0.0;
  double velocity = 0.0;
};

struct MountainCarV0Dynamics {
  double force = 0.001;
  double gravity = 0.0025;
};

struct MountainCarV0Task {
  using State = MountainCarV0State;
  using Dynamics = MountainCarV0Dynamics;
  static Dynamics FromParams(const EnvParams& params);
  // MountainCarEnv.reset: position U(-0.6, -0.4), velocity 0.
  static State InitialState(Rng& rng);
  // One MountainCarEnv.step with action 0, 1 or 2.
  static ClassicTransition<State> Step(const State& state, int action, const Dynamics& dynamics);
  static void Observe(const State& state, float* obs);
  static bool IsFinite(const State& state);
  static void Break(State& state);
};

using MountainCarV0Env = ClassicControlEnv<MountainCarV0Task>;

EnvSpec MountainCarV0Spec();
// Train at Gymnasium's values; sweep the engine's force and gravity one at a time.
PerturbationFamily MountainCarV0Family();
std::unique_ptr<BatchedEnv> MakeMountainCarV0(const EnvSpec& spec,
                                              std::vector<EnvInstanceConfig> instances,
                                              int episode_length);

}  // namespace metapg
