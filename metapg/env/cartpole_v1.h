#pragma once

// Gymnasium's CartPole-v1 (gymnasium/envs/classic_control/cartpole.py, CartPoleEnv, at
// commit 3f0476a8cc; the TimeLimit of 500 steps from gymnasium/envs/__init__.py). Explicit
// Euler with tau = 0.02 s; two actions, 0 pushes the cart with -10 N and 1 with +10 N;
// reward +1 every step, the terminal one included; the episode terminates when |x| > 2.4 m or
// |theta| > 12 degrees. Computed in double, observed in float as Gymnasium returns it.
//
// Parameters: pole_half_length (Gymnasium's `length`, which is half the pole's length) and
// cart_mass (`masscart`), for the generalization sweeps.

#include <memory>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/env/classic_control_env.h"
#include "metapg/env/perturbation.h"

namespace metapg {

struct CartpoleV1State {
  double x = 0.0;          // cart position (m)
  double x_dot = 0.0;      // m/s
  double theta = 0.0;      // pole angle (rad), 0 is upright
  double theta_dot = 0.0;  // rad/s
};

struct CartpoleV1Dynamics {
  double gravity = 9.8;
  double cart_mass = 1.0;
  double pole_mass = 0.1;
  double pole_half_length = 0.5;
  double force = 10.0;
};

struct CartpoleV1Task {
  using State = CartpoleV1State;
  using Dynamics = CartpoleV1Dynamics;
  static Dynamics FromParams(const EnvParams& params);
  // CartPoleEnv.reset: the four state values U(-0.05, 0.05), in state order.
  static State InitialState(Rng& rng);
  // One CartPoleEnv.step with action 0 or 1.
  static ClassicTransition<State> Step(const State& state, int action, const Dynamics& dynamics);
  static void Observe(const State& state, float* obs);
  static bool IsFinite(const State& state);
  static void Break(State& state);
};

using CartpoleV1Env = ClassicControlEnv<CartpoleV1Task>;

// 12 degrees in radians, as Gymnasium computes it: 12 * 2 * pi / 360.
double CartpoleV1ThetaThreshold();

EnvSpec CartpoleV1Spec();
// Train at Gymnasium's values; sweep the pole's half-length and the cart's mass one at a time.
PerturbationFamily CartpoleV1Family();
std::unique_ptr<BatchedEnv> MakeCartpoleV1(const EnvSpec& spec,
                                           std::vector<EnvInstanceConfig> instances,
                                           int episode_length);

}  // namespace metapg
