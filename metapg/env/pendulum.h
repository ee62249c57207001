#pragma once

// Gymnasium's Pendulum-v1 (gymnasium/envs/classic_control/pendulum.py, PendulumEnv), with
// the pendulum's mass and length as parameters (paper App. C). Computed in double, observed
// in float. Action [-1, 1] maps to torque [-2, 2] N·m.
//
// Two registrations: "pendulum" runs the paper's 2,000-step episodes (Table 2);
// "pendulum_v1" runs Gymnasium's TimeLimit of 200 steps, for comparison with published
// Pendulum-v1 numbers. Both use the return bounds [-2000, 0] of Table 2.

#include <memory>
#include <vector>

#include "metapg/env/batched_env.h"
#include "metapg/env/perturbation.h"

namespace metapg {

struct PendulumState {
  double theta = 0.0;      // rad, 0 is upright; not wrapped, as in Gymnasium
  double theta_dot = 0.0;  // rad/s
};

struct PendulumDynamics {
  double mass = 1.0;
  double length = 1.0;
  double gravity = 10.0;
};

struct PendulumTransition {
  PendulumState next;
  double reward = 0.0;
};

// ((x + pi) mod 2pi) - pi with Python's float modulo (the result takes the divisor's sign).
double AngleNormalize(double x);

// One PendulumEnv.step: clip the torque to +-2, cost on the pre-step state, semi-implicit
// Euler with the speed clipped to +-8 before the angle is integrated.
PendulumTransition PendulumStep(const PendulumState& state, double torque,
                                const PendulumDynamics& dynamics);

class PendulumEnv final : public BatchedEnv {
 public:
  PendulumEnv(EnvSpec spec, std::vector<EnvInstanceConfig> instances, int episode_length);

  void Reset(int instance, float* obs) override;
  void Step(const float* actions, const StepOutput& out) override;
  void BreakStateForTest(int instance) override;

  const PendulumState& state(int instance) const { return states_[instance]; }
  // Test hook: puts an instance in a chosen state.
  void SetStateForTest(int instance, const PendulumState& state) { states_[instance] = state; }

 private:
  std::vector<PendulumDynamics> dynamics_;
  std::vector<PendulumState> states_;
};

EnvSpec PendulumSpec();
// The same task with Gymnasium's 200-step TimeLimit.
EnvSpec PendulumV1Spec();
// Table 2: train at mass = length = 1; sweep mass and length one at a time.
PerturbationFamily PendulumFamily();
std::unique_ptr<BatchedEnv> MakePendulum(const EnvSpec& spec,
                                         std::vector<EnvInstanceConfig> instances,
                                         int episode_length);

}  // namespace metapg
