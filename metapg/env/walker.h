#pragma once

// RWRL Walker (realworldrl_suite/environments/walker.py, realworld_walk and realworld_stand)
// on dm_control's planar walker (suite/walker.py), with the thigh length perturbed as RWRL
// does it: for both legs the thigh geom gets pos "0 0 -L" and size "0.05 L", and the leg body
// pos "0 0 -(0.25 + 2L)"; masses follow from MuJoCo's density (the model is rebuilt).
// dm_control's reward (stand height 1.2; walk speed 1), 1,000 control steps of 0.025 s
// (10 physics steps of 0.0025 s), 6 actuators in [-1, 1] (gears 100, 50, 20 per leg).
//
// Observation (24, dm_control's order): orientations (xx, xz of the 7 bodies' xmat), torso
// height, qvel (rootz, rootx, rooty, then the 6 joints).
// Initial state: dm_control's randomize_limited_and_rotational_joints; no settling.

#include <memory>
#include <string>
#include <vector>

#include "metapg/env/batched_env.h"
#include "metapg/env/perturbation.h"

namespace metapg {

// assets/mujoco/walker.xml with both thighs set to half-length L.
std::string WalkerModelXml(double thigh_length);

// dm_control walker PlanarWalker.get_reward. move_speed 0 is the stand task.
double WalkerReward(double torso_height, double torso_upright, double horizontal_velocity,
                    double move_speed);

EnvSpec WalkerWalkSpec();
EnvSpec WalkerStandSpec();
// Table 2: train at thigh length 0.225; sweep .1 ... .7 (15 values).
PerturbationFamily WalkerFamily();
std::unique_ptr<BatchedEnv> MakeWalkerWalk(const EnvSpec& spec,
                                           std::vector<EnvInstanceConfig> instances,
                                           int episode_length);
std::unique_ptr<BatchedEnv> MakeWalkerStand(const EnvSpec& spec,
                                            std::vector<EnvInstanceConfig> instances,
                                            int episode_length);

}  // namespace metapg
