#include "metapg/env/mountaincar_v0.h"

#include <algorithm>
#include <limits>

namespace metapg {
namespace {

constexpr double kMinPosition = -1.2;
constexpr double kMaxPosition = 0.6;
constexpr double kMaxSpeed = 0.07;
constexpr double kGoalPosition = 0.5;
constexpr double kGoalVelocity = 0.0;

}  // namespace

MountainCarV0Dynamics MountainCarV0Task::FromParams(const EnvParams& params) {
  return {.force = params.at("force"), .gravity = params.at("gravity")};
}

MountainCarV0State MountainCarV0Task::InitialState(Rng& rng) {
  return {.position = rng.Uniform(-0.6, -0.4), .velocity = 0.0};
}

ClassicTransition<MountainCarV0State> MountainCarV0Task::Step(const MountainCarV0State& s,
                                                              int action,
                                                              const MountainCarV0Dynamics& d) {
  double velocity = s.velocity;
  velocity += (action - 1) * d.force + std::cos(3 * s.position) * (-d.gravity);
  velocity = std::clamp(velocity, -kMaxSpeed, kMaxSpeed);
  double position = s.position + velocity;
  position = std::clamp(position, kMinPosition, kMaxPosition);
  if (position == kMinPosition && velocity < 0) velocity = 0;
  ClassicTransition<MountainCarV0State> t;
  t.next = {.position = position, .velocity = velocity};
  t.terminated = position >= kGoalPosition && velocity >= kGoalVelocity;
  t.reward = -1.0;
  return t;
}

void MountainCarV0Task::Observe(const MountainCarV0State& state, float* obs) {
  obs[0] = static_cast<float>(state.position);
  obs[1] = static_cast<float>(state.velocity);
}

bool MountainCarV0Task::IsFinite(const MountainCarV0State& s) {
  return std::isfinite(s.position) && std::isfinite(s.velocity);
}

void MountainCarV0Task::Break(MountainCarV0State& state) {
  state.velocity = std::numeric_limits<double>::quiet_NaN();
}

EnvSpec MountainCarV0Spec() {
  EnvSpec spec;
  spec.name = "mountaincar_v0";
  spec.description =
      "Gymnasium MountainCar-v0: drive up the hill, 3 actions, terminates, 200 steps";
  spec.obs_dim = 2;
  spec.action_dim = 1;
  spec.action_space = ActionSpace::kDiscrete;
  spec.num_actions = 3;
  spec.can_terminate = true;
  spec.episode_length = 200;
  // the task has no time unit: one step is one unit.
  spec.control_timestep = 1.0;
  // -1 per step: -200 never reaches the flag; 0 bounds every return from above
  // (docs/ENVIRONMENTS.md says why not Co-Reyes' -110).
  spec.return_bounds = {.min = -200.0, .max = 0.0};
  spec.reward_range = {.min = -1.0, .max = -1.0};
  // the sweeps stay within [1/2, 2] of the defaults; the bounds only keep the physics finite.
  spec.params = {
      {.name = "force",
       .default_value = 0.001,
       .min_value = 0.0,
       .max_value = 1.0,
       .description = "the engine's velocity change per step, Gymnasium's `force`"},
      {.name = "gravity",
       .default_value = 0.0025,
       .min_value = 0.0,
       .max_value = 1.0,
       .description = "gravity's velocity change per step at the slope's steepest, `gravity`"},
  };
  return spec;
}

PerturbationFamily MountainCarV0Family() {
  // Gymnasium's value times 1/2, 2/3, 4/5, 1, 5/4, 3/2, 2 (why: docs/ENVIRONMENTS.md).
  return {
      .train = {{"force", 0.001}, {"gravity", 0.0025}},
      .sweeps = {
          {.name = "force", .param = "force", .values = LogSymmetricSweep(0.001, {1.25, 1.5, 2.0})},
          {.name = "gravity",
           .param = "gravity",
           .values = LogSymmetricSweep(0.0025, {1.25, 1.5, 2.0})}}};
}

std::unique_ptr<BatchedEnv> MakeMountainCarV0(const EnvSpec& spec,
                                              std::vector<EnvInstanceConfig> instances,
                                              int episode_length) {
  return std::make_unique<MountainCarV0Env>(spec, std::move(instances), episode_length);
}

}  // namespace metapg
