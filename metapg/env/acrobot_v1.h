#pragma once

// Gymnasium's Acrobot-v1 (gymnasium/envs/classic_control/acrobot.py, AcrobotEnv, at commit
// 3f0476a8cc; the TimeLimit of 500 steps from gymnasium/envs/__init__.py): two links, the
// joint between them actuated. Three actions, torque -1, 0, +1; one RK4 step of dt = 0.2 s
// with the "book" dynamics (book_or_nips = "book"); the angles wrapped to [-pi, pi] and the
// speeds clipped to 4 pi and 9 pi after the step; reward -1 per step and 0 on the terminal
// one; the episode terminates when -cos(theta1) - cos(theta1 + theta2) > 1. The observation
// is Gymnasium's [cos th1, sin th1, cos th2, sin th2, th1_dot, th2_dot].
//
// Parameters: link_length_1/2 and link_mass_1/2. At the defaults they are Gymnasium's
// constants. A link's centre of mass stays at its middle (lc = l/2, Gymnasium's 0.5 at l = 1)
// and both moments of inertia stay Gymnasium's 1. Gymnasium's LINK_LENGTH_2 only draws the
// link; here link_length_2 moves link 2's centre of mass. The termination rule is Gymnasium's
// at every parameter value: it reads the angles only.

#include <memory>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/env/classic_control_env.h"
#include "metapg/env/perturbation.h"

namespace metapg {

struct AcrobotV1State {
  double theta1 = 0.0;  // rad, 0 is hanging down
  double theta2 = 0.0;  // rad, relative to link 1
  double theta1_dot = 0.0;
  double theta2_dot = 0.0;
};

struct AcrobotV1Dynamics {
  double link_length_1 = 1.0;
  double link_mass_1 = 1.0;
  double link_mass_2 = 1.0;
  double link_com_1 = 0.5;  // centre of mass of each link from its joint (m)
  double link_com_2 = 0.5;
  double link_moi = 1.0;  // moment of inertia of each link
  double gravity = 9.8;
};

struct AcrobotV1Task {
  using State = AcrobotV1State;
  using Dynamics = AcrobotV1Dynamics;
  static Dynamics FromParams(const EnvParams& params);
  // AcrobotEnv.reset: the four state values U(-0.1, 0.1), in state order, rounded to float
  // (Gymnasium casts the initial state to float32).
  static State InitialState(Rng& rng);
  // One AcrobotEnv.step with action 0, 1 or 2 (torque -1, 0, +1).
  static ClassicTransition<State> Step(const State& state, int action, const Dynamics& dynamics);
  static void Observe(const State& state, float* obs);
  static bool IsFinite(const State& state);
  static void Break(State& state);
};

using AcrobotV1Env = ClassicControlEnv<AcrobotV1Task>;

EnvSpec AcrobotV1Spec();
// Train at Gymnasium's values; sweep each link's length and mass one at a time.
PerturbationFamily AcrobotV1Family();
std::unique_ptr<BatchedEnv> MakeAcrobotV1(const EnvSpec& spec,
                                          std::vector<EnvInstanceConfig> instances,
                                          int episode_length);

}  // namespace metapg
