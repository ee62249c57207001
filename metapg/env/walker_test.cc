#include "metapg/env/walker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "metapg/env/mujoco_env.h"
#include "metapg/env/registry.h"

namespace metapg {
namespace {

constexpr double kPi = std::numbers::pi;
MujocoEnv& AsMujoco(BatchedEnv& env) { return dynamic_cast<MujocoEnv&>(env); }

TEST(WalkerTest, LoadsTheProjectModelWithDmControlPhysics) {
  auto env = MakeBatchedEnv("walker_walk", {Seeded(0)});
  const mjModel* m = AsMujoco(*env).model(0);
  EXPECT_EQ(m->nq, 9);
  EXPECT_EQ(m->nv, 9);
  EXPECT_EQ(m->nu, 6);
  EXPECT_EQ(m->nbody, 8);
  EXPECT_EQ(m->opt.timestep, 0.0025);
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  const double gears[] = {100, 50, 20, 100, 50, 20};
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(m->actuator_gear[6 * j], gears[j]) << j;
    EXPECT_EQ(m->actuator_ctrlrange[2 * j], -1.0);
    EXPECT_EQ(m->actuator_ctrlrange[2 * j + 1], 1.0);
  }
  const int hip = mj_name2id(m, mjOBJ_JOINT, "right_hip");
  const int knee = mj_name2id(m, mjOBJ_JOINT, "left_knee");
  const int ankle = mj_name2id(m, mjOBJ_JOINT, "right_ankle");
  EXPECT_NEAR(m->jnt_range[2 * hip], -20 * kPi / 180, 1e-12);
  EXPECT_NEAR(m->jnt_range[2 * hip + 1], 100 * kPi / 180, 1e-12);
  EXPECT_NEAR(m->jnt_range[2 * knee], -150 * kPi / 180, 1e-12);
  EXPECT_NEAR(m->jnt_range[2 * ankle + 1], 45 * kPi / 180, 1e-12);
  // FACTS §2, checked with Debian MuJoCo 2.2.2 on dm_control's walker.xml.
  EXPECT_NEAR(m->body_mass[1], 10.673, 5e-4);
  EXPECT_NEAR(m->body_mass[mj_name2id(m, mjOBJ_BODY, "right_thigh")], 4.058, 5e-4);
  EXPECT_NEAR(m->body_mass[mj_name2id(m, mjOBJ_BODY, "right_leg")], 2.781, 5e-4);
  EXPECT_NEAR(m->body_mass[mj_name2id(m, mjOBJ_BODY, "right_foot")], 2.094, 5e-4);
  EXPECT_EQ(env->spec().episode_length, 1000);
  EXPECT_EQ(env->spec().control_timestep, 0.025);
}

// RWRL walker.py: thigh geom pos "0 0 -L", size "0.05 L", leg body pos "0 0 -(0.25 + 2L)";
// masses follow from density 1000.
TEST(WalkerTest, ThighLengthAtEverySweepValueFollowsRwrl) {
  const EnvRegistration& entry = FindEnv("walker_walk");
  std::vector<EnvInstanceConfig> configs;
  for (const EnvParams& p : SweepConfigs(entry.spec, entry.family, entry.family.sweeps[0])) {
    configs.push_back(Seeded(0, p));
  }
  ASSERT_EQ(configs.size(), 15u);
  auto env = MakeBatchedEnv("walker_walk", configs);
  auto reference = MakeBatchedEnv("walker_walk", {Seeded(0)});
  const mjModel* d = AsMujoco(*reference).model(0);
  std::vector<int> thighs, legs, thigh_geoms;
  for (const char* side : {"right", "left"}) {
    thighs.push_back(mj_name2id(d, mjOBJ_BODY, (std::string(side) + "_thigh").c_str()));
    legs.push_back(mj_name2id(d, mjOBJ_BODY, (std::string(side) + "_leg").c_str()));
    thigh_geoms.push_back(mj_name2id(d, mjOBJ_GEOM, (std::string(side) + "_thigh").c_str()));
  }
  auto contains = [](const std::vector<int>& v, int x) {
    return std::find(v.begin(), v.end(), x) != v.end();
  };
  for (int i = 0; i < env->num_instances(); ++i) {
    const double l = entry.family.sweeps[0].values[i];
    SCOPED_TRACE(testing::Message() << "L=" << l);
    const mjModel* m = AsMujoco(*env).model(i);
    const double mass = 1000 * (kPi * 0.05 * 0.05 * 2 * l + 4.0 / 3 * kPi * 0.05 * 0.05 * 0.05);
    for (int side = 0; side < 2; ++side) {
      EXPECT_NEAR(m->body_mass[thighs[side]], mass, 1e-12 * mass);
      EXPECT_NEAR(m->body_pos[3 * legs[side] + 2], -(0.25 + 2 * l), 1e-15);
      EXPECT_EQ(m->body_pos[3 * legs[side]], 0.0);
      EXPECT_NEAR(m->geom_pos[3 * thigh_geoms[side] + 2], -l, 1e-15);
      EXPECT_EQ(m->geom_size[3 * thigh_geoms[side]], 0.05);
      EXPECT_NEAR(m->geom_size[3 * thigh_geoms[side] + 1], l, 1e-15);
    }
    for (int b = 0; b < d->nbody; ++b) {
      if (contains(thighs, b)) continue;
      EXPECT_EQ(m->body_mass[b], d->body_mass[b]) << "body " << b;
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(m->body_inertia[3 * b + k], d->body_inertia[3 * b + k]) << "body " << b;
        EXPECT_EQ(m->body_ipos[3 * b + k], d->body_ipos[3 * b + k]) << "body " << b;
      }
      if (contains(legs, b)) continue;
      for (int k = 0; k < 3; ++k) EXPECT_EQ(m->body_pos[3 * b + k], d->body_pos[3 * b + k]);
    }
    for (int g = 0; g < d->ngeom; ++g) {
      if (contains(thigh_geoms, g)) continue;
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(m->geom_size[3 * g + k], d->geom_size[3 * g + k]) << "geom " << g;
        EXPECT_EQ(m->geom_pos[3 * g + k], d->geom_pos[3 * g + k]) << "geom " << g;
      }
    }
    for (int k = 0; k < 2 * d->njnt; ++k) EXPECT_EQ(m->jnt_range[k], d->jnt_range[k]);
    for (int k = 0; k < 3 * d->njnt; ++k) EXPECT_EQ(m->jnt_pos[k], d->jnt_pos[k]);
    for (int k = 0; k < d->nv; ++k) EXPECT_EQ(m->dof_damping[k], d->dof_damping[k]);
    for (int k = 0; k < 6 * d->nu; ++k) EXPECT_EQ(m->actuator_gear[k], d->actuator_gear[k]);
  }
}

// Hand-computed from dm_control walker.PlanarWalker.get_reward.
TEST(WalkerTest, RewardMatchesHandValues) {
  EXPECT_EQ(WalkerReward(1.3, 1.0, 0.0, /*move_speed=*/0.0), 1.0);
  EXPECT_EQ(WalkerReward(1.3, 1.0, 1.5, /*move_speed=*/1.0), 1.0);
  EXPECT_NEAR(WalkerReward(1.0, 0.9, 0.5, 1.0), 0.47728202783965984, 1e-15);
  EXPECT_NEAR(WalkerReward(0.9, 0.5, 0.8, 1.0), 0.5077133282439682, 1e-15);
  EXPECT_NEAR(WalkerReward(0.1, 0.0, 0.0, 1.0), 0.020887758391504044, 1e-15);
  EXPECT_NEAR(WalkerReward(0.1, -1.0, 0.0, 0.0), 0.00032655034902424906, 1e-15);
}

// Puts the walker in a chosen pose and steps it once with zero action.
float StepFromPose(BatchedEnv& env, double rootz, double rooty, float* obs) {
  float reward;
  uint8_t fault, truncated;
  env.Reset(0, obs);
  const mjModel* m = AsMujoco(env).model(0);
  mjData* d = AsMujoco(env).mutable_data_for_test(0);
  mj_resetData(m, d);
  d->qpos[0] = rootz;
  d->qpos[2] = rooty;
  mj_forward(m, d);
  const float zeros[6] = {};
  env.Step(zeros, {obs, &reward, &fault, &truncated});
  EXPECT_EQ(fault, kFaultNone);
  return reward;
}

TEST(WalkerTest, FallenWalkerEarnsAboutZeroAndStandingOneAboutOne) {
  auto walk = MakeBatchedEnv("walker_walk", {Seeded(0)});
  auto stand = MakeBatchedEnv("walker_stand", {Seeded(0)});
  float obs[24];
  // lying on its back: torso axis horizontal, 0.07 m (its radius) above the floor.
  EXPECT_LT(StepFromPose(*walk, -1.23, kPi / 2, obs), 0.03);
  EXPECT_LT(StepFromPose(*stand, -1.23, kPi / 2, obs), 0.13);
  // upside down, torso centre at 0.4 m: (3 * 0.1^((0.8 / 0.6)^2) + 0) / 4 = 0.0125.
  EXPECT_LT(StepFromPose(*stand, -0.9, kPi, obs), 0.0135);
  // the initial pose, legs straight: torso at 1.3 m, upright.
  EXPECT_GT(StepFromPose(*stand, 0.0, 0.0, obs), 0.99);
}

TEST(WalkerTest, ObservationIsDmControlLayout) {
  auto env = MakeBatchedEnv("walker_walk", {Seeded(2)});
  float obs[24], reward;
  uint8_t fault, truncated;
  env->Reset(0, obs);
  const float action[6] = {0.5f, -0.5f, 0.2f, -0.1f, 0.9f, -1.0f};
  for (int t = 0; t < 20; ++t) env->Step(action, {obs, &reward, &fault, &truncated});
  const mjData* d = AsMujoco(*env).data(0);
  for (int b = 0; b < 7; ++b) {
    EXPECT_EQ(obs[2 * b], static_cast<float>(d->xmat[9 * (b + 1) + 0])) << b;
    EXPECT_EQ(obs[2 * b + 1], static_cast<float>(d->xmat[9 * (b + 1) + 2])) << b;
  }
  EXPECT_EQ(obs[14], static_cast<float>(d->xpos[3 * 1 + 2]));
  for (int k = 0; k < 9; ++k) EXPECT_EQ(obs[15 + k], static_cast<float>(d->qvel[k])) << k;
  // planar: the torso height follows rootz, the orientation rooty.
  EXPECT_NEAR(d->xpos[5], 1.3 + d->qpos[0], 1e-9);
  EXPECT_NEAR(obs[0], std::cos(d->qpos[2]), 1e-6);
  EXPECT_NEAR(d->time, 20 * 0.025, 1e-9);
  // the observation is of the new state: kinematics were brought up to date after the step.
  mjData* check = mj_makeData(AsMujoco(*env).model(0));
  mj_copyData(check, AsMujoco(*env).model(0), d);
  mj_forward(AsMujoco(*env).model(0), check);
  for (int k = 0; k < 9 * 8; ++k) EXPECT_EQ(check->xmat[k], d->xmat[k]);
  EXPECT_EQ(check->sensordata[0], d->sensordata[0]);
  mj_deleteData(check);
}

TEST(WalkerTest, InitialStateRandomizesLimitedAndRotationalJoints) {
  auto env = MakeBatchedEnv("walker_walk", {Seeded(3)});
  const mjModel* m = AsMujoco(*env).model(0);
  float obs[24];
  double rooty_sum2 = 0;
  const int n = 500;
  for (int k = 0; k < n; ++k) {
    env->Reset(0, obs);
    const mjData* d = AsMujoco(*env).data(0);
    ASSERT_EQ(d->qpos[0], 0.0);  // rootz: unlimited slide, left alone
    ASSERT_EQ(d->qpos[1], 0.0);  // rootx
    ASSERT_GE(d->qpos[2], -kPi);
    ASSERT_LE(d->qpos[2], kPi);
    rooty_sum2 += d->qpos[2] * d->qpos[2];
    for (int j = 3; j < m->njnt; ++j) {
      ASSERT_GE(d->qpos[j], m->jnt_range[2 * j]) << j;
      ASSERT_LE(d->qpos[j], m->jnt_range[2 * j + 1]) << j;
    }
    for (int i = 0; i < m->nv; ++i) ASSERT_EQ(d->qvel[i], 0.0);
    ASSERT_NEAR(obs[14], 1.3f, 1e-6);  // no settling: the torso starts at 1.3 m
  }
  EXPECT_NEAR(rooty_sum2 / n, kPi * kPi / 3, 0.15 * kPi * kPi / 3);
}

}  // namespace
}  // namespace metapg
