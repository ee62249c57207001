#pragma once

// RWRL Cartpole (realworldrl_suite/environments/cartpole.py, realworld_swingup and
// realworld_balance) on dm_control's cart-pole model (suite/cartpole.py), with the pole
// length perturbed as RWRL does it: the pole geom's fromto becomes "0 0 0 0 0 L" and its
// mass L/10. Unlike RWRL's default spec, L is not clipped to [0.3, 3]: the paper sweeps down
// to 0.1. Smooth (non-sparse) reward, 1,000 steps of 0.01 s, action = motor control in
// [-1, 1] (gear 10, so 10 N at |u| = 1).
//
// Observation (5, dm_control's order): cart x, cos(pole angle) (xmat zz), sin (xmat xz),
// cart velocity, pole angular velocity.

#include <memory>
#include <string>
#include <vector>

#include "metapg/env/batched_env.h"
#include "metapg/env/perturbation.h"

namespace metapg {

// assets/mujoco/cartpole.xml with the pole class geom set for length L.
std::string CartpoleModelXml(double pole_length);

// dm_control cartpole _get_reward(sparse=False): upright * centered * small_control *
// small_velocity, each factor in [0, 1].
double CartpoleReward(double cart_position, double pole_angle_cosine, double control,
                      double angular_velocity);

EnvSpec CartpoleSwingupSpec();
EnvSpec CartpoleBalanceSpec();
// Table 2: train at pole length 1.0; sweep 0.1 to 3.0 in steps of 0.1.
PerturbationFamily CartpoleFamily();
std::unique_ptr<BatchedEnv> MakeCartpoleSwingup(const EnvSpec& spec,
                                                std::vector<EnvInstanceConfig> instances,
                                                int episode_length);
std::unique_ptr<BatchedEnv> MakeCartpoleBalance(const EnvSpec& spec,
                                                std::vector<EnvInstanceConfig> instances,
                                                int episode_length);

}  // namespace metapg
