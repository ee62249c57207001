#include "metapg/env/cartpole.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "metapg/env/mujoco_env.h"
#include "metapg/env/registry.h"

namespace metapg {
namespace {

MujocoEnv& AsMujoco(BatchedEnv& env) { return dynamic_cast<MujocoEnv&>(env); }

TEST(CartpoleTest, LoadsTheProjectModelWithDmControlPhysics) {
  auto env = MakeBatchedEnv("cartpole_swingup", {Seeded(0)});
  const mjModel* m = AsMujoco(*env).model(0);
  EXPECT_EQ(m->nq, 2);
  EXPECT_EQ(m->nv, 2);
  EXPECT_EQ(m->nu, 1);
  EXPECT_EQ(m->opt.timestep, 0.01);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  EXPECT_TRUE(m->opt.disableflags & mjDSBL_CONTACT);
  EXPECT_EQ(m->actuator_gear[0], 10.0);
  EXPECT_EQ(m->actuator_ctrlrange[0], -1.0);
  EXPECT_EQ(m->actuator_ctrlrange[1], 1.0);
  const int slider = mj_name2id(m, mjOBJ_JOINT, "slider");
  EXPECT_EQ(m->jnt_range[2 * slider], -1.8);
  EXPECT_EQ(m->jnt_range[2 * slider + 1], 1.8);
  EXPECT_EQ(m->dof_damping[0], 5e-4);
  EXPECT_EQ(m->dof_damping[1], 2e-6);
  EXPECT_EQ(m->body_mass[mj_name2id(m, mjOBJ_BODY, "cart")], 1.0);
  EXPECT_EQ(env->spec().episode_length, 1000);
}

// RWRL cartpole.py: fromto "0 0 0 0 0 L", mass L/10; nothing else changes.
TEST(CartpoleTest, PoleLengthAtEverySweepValueFollowsRwrl) {
  const EnvRegistration& entry = FindEnv("cartpole_swingup");
  std::vector<EnvInstanceConfig> configs;
  for (const EnvParams& p : SweepConfigs(entry.spec, entry.family, entry.family.sweeps[0])) {
    configs.push_back(Seeded(0, p));
  }
  ASSERT_EQ(configs.size(), 30u);
  auto env = MakeBatchedEnv("cartpole_swingup", configs);
  auto reference = MakeBatchedEnv("cartpole_swingup", {Seeded(0)});
  const mjModel* d = AsMujoco(*reference).model(0);
  const int pole = mj_name2id(d, mjOBJ_BODY, "pole_1");
  const int pole_geom = mj_name2id(d, mjOBJ_GEOM, "pole_1");
  for (int i = 0; i < env->num_instances(); ++i) {
    const double length = (i + 1) / 10.0;
    ASSERT_EQ(env->params(i).at("pole_length"), length);
    const mjModel* m = AsMujoco(*env).model(i);
    SCOPED_TRACE(testing::Message() << "L=" << length);
    EXPECT_NEAR(m->body_mass[pole], length / 10, 1e-15);
    EXPECT_NEAR(2 * m->geom_size[3 * pole_geom + 1], length, 1e-14);
    EXPECT_NEAR(m->geom_pos[3 * pole_geom + 2], length / 2, 1e-14);
    EXPECT_EQ(m->geom_size[3 * pole_geom], 0.045);
    // the pole's centre of mass sits at its middle.
    EXPECT_NEAR(m->body_ipos[3 * pole + 2], length / 2, 1e-14);
    for (int b = 0; b < d->nbody; ++b) {
      if (b == pole) continue;
      EXPECT_EQ(m->body_mass[b], d->body_mass[b]) << "body " << b;
      for (int k = 0; k < 3; ++k) EXPECT_EQ(m->body_inertia[3 * b + k], d->body_inertia[3 * b + k]);
    }
    for (int k = 0; k < 3 * d->nbody; ++k) EXPECT_EQ(m->body_pos[k], d->body_pos[k]);
    for (int g = 0; g < d->ngeom; ++g) {
      if (g == pole_geom) continue;
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(m->geom_size[3 * g + k], d->geom_size[3 * g + k]);
        EXPECT_EQ(m->geom_pos[3 * g + k], d->geom_pos[3 * g + k]);
      }
    }
    for (int k = 0; k < d->nv; ++k) EXPECT_EQ(m->dof_damping[k], d->dof_damping[k]);
    for (int k = 0; k < 2 * d->njnt; ++k) EXPECT_EQ(m->jnt_range[k], d->jnt_range[k]);
    EXPECT_EQ(m->actuator_gear[0], d->actuator_gear[0]);
    EXPECT_EQ(m->opt.timestep, d->opt.timestep);
  }
}

// Hand-computed from dm_control cartpole._get_reward (gaussian tolerance = 0.1^(d^2)).
TEST(CartpoleTest, RewardMatchesHandValues) {
  EXPECT_EQ(CartpoleReward(0, 1, 0, 0), 1.0);
  EXPECT_EQ(CartpoleReward(0, -1, 0, 0), 0.0);
  // upright .5; centered (1 + .1^.25)/2; control (4 + .75)/5; velocity (1 + .1^.16)/2.
  EXPECT_NEAR(CartpoleReward(1.0, 0.0, 0.5, 2.0), 0.31388207113104843, 1e-15);
  EXPECT_NEAR(CartpoleReward(-0.5, -0.5, -1.0, -10.0), 0.09330754598962007, 1e-15);
  EXPECT_NEAR(CartpoleReward(3.0, 0.8, 0.2, 0.0), 0.4489102916756497, 1e-15);
}

TEST(CartpoleTest, UprightCentredStillPoleEarnsAboutOnePerStep) {
  auto env = MakeBatchedEnv("cartpole_balance", {Seeded(0)});
  float obs[5], reward;
  uint8_t fault, truncated;
  env->Reset(0, obs);
  mjData* data = AsMujoco(*env).mutable_data_for_test(0);
  const mjModel* model = AsMujoco(*env).model(0);
  mj_resetData(model, data);
  mj_forward(model, data);
  const float action = 0.0f;
  for (int t = 0; t < 20; ++t) {
    env->Step(&action, {obs, &reward, &fault, &truncated});
    EXPECT_NEAR(reward, 1.0, 1e-6) << t;
    EXPECT_EQ(fault, kFaultNone);
  }
  EXPECT_NEAR(obs[1], 1.0f, 1e-6);
}

TEST(CartpoleTest, ObservationIsDmControlLayout) {
  auto env = MakeBatchedEnv("cartpole_swingup", {Seeded(4)});
  float obs[5], reward;
  uint8_t fault, truncated;
  env->Reset(0, obs);
  const float action = 0.7f;
  for (int t = 0; t < 30; ++t) env->Step(&action, {obs, &reward, &fault, &truncated});
  const mjData* data = AsMujoco(*env).data(0);
  EXPECT_EQ(obs[0], static_cast<float>(data->qpos[0]));
  // hinge about y: xmat zz = cos(angle), xz = sin(angle).
  EXPECT_NEAR(obs[1], std::cos(data->qpos[1]), 1e-6);
  EXPECT_NEAR(obs[2], std::sin(data->qpos[1]), 1e-6);
  EXPECT_EQ(obs[3], static_cast<float>(data->qvel[0]));
  EXPECT_EQ(obs[4], static_cast<float>(data->qvel[1]));
  EXPECT_EQ(data->ctrl[0], static_cast<double>(0.7f));
  EXPECT_NEAR(data->time, 0.3, 1e-12);
}

TEST(CartpoleTest, InitialStatesFollowDmControl) {
  auto swingup = MakeBatchedEnv("cartpole_swingup", {Seeded(1)});
  auto balance = MakeBatchedEnv("cartpole_balance", {Seeded(1)});
  float obs[5];
  double sum = 0, sum2 = 0;
  const int n = 1000;
  for (int k = 0; k < n; ++k) {
    swingup->Reset(0, obs);
    const mjData* s = AsMujoco(*swingup).data(0);
    const double dev = s->qpos[1] - std::numbers::pi;
    sum += dev;
    sum2 += dev * dev;
    ASSERT_LT(std::abs(s->qpos[0]), 0.06);
    balance->Reset(0, obs);
    const mjData* b = AsMujoco(*balance).data(0);
    ASSERT_LE(std::abs(b->qpos[0]), 0.1);
    ASSERT_LE(std::abs(b->qpos[1]), 0.034);
    ASSERT_LT(std::abs(b->qvel[0]), 0.06);
  }
  // swingup: hinge = pi + 0.01 N(0, 1).
  // 4 standard errors: 4 * 0.01 / sqrt(n) for the mean, about 4 * 0.01 / sqrt(2n) for the std.
  EXPECT_NEAR(sum / n, 0.0, 0.0013);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.001);
}

}  // namespace
}  // namespace metapg
